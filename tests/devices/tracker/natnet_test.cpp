// The NatNet parser against packets a real Motive sent (natnet_captures.hpp), against
// NatNet 4.0 and 4.1 packets written out here field by field from NaturalPoint's layout
// (nothing of ours encodes them), against every truncation of the captures; and the tracker
// device against a Motive stand-in over loopback that answers with the captured bytes.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <cstring>
#include <fstream>

#include "cave/core/config.hpp"
#include "cave/tracker/natnet.hpp"
#include "natnet_captures.hpp"
#include "tracker_peers.hpp"

namespace cave::natnet {
namespace capture = test::natnet_capture;
using test::LittleEndian;

namespace {

std::span<const std::uint8_t> payload_of(const std::vector<std::uint8_t>& packet) {
    Packet p;
    std::string error;
    EXPECT_TRUE(split_packet(packet, p, error)) << error;
    return p.payload;
}

constexpr Version v3{3, 0}, v40{4, 0}, v41{4, 1};

void rigid_body(LittleEndian& w, std::int32_t id, vec3 p, quat q, float error, std::int16_t params) {
    w.i32(id).f32(p.x).f32(p.y).f32(p.z).f32(q.x).f32(q.y).f32(q.z).f32(q.w).f32(error).i16(params);
}

// A frame as NatNet 4.0 (no section sizes) or 4.1 (sizes, assets, a precision timestamp) lays
// it out: a marker set, one loose marker, two rigid bodies (the second not tracked), a skeleton
// of one bone, an asset (4.1), two labelled markers, a force plate, no devices.
std::vector<std::uint8_t> frame_payload(bool v41_layout, std::int16_t frame_params = 0) {
    LittleEndian w;
    const auto size = [&](std::size_t bytes) {
        if (v41_layout) w.i32(static_cast<std::int32_t>(bytes));
    };
    w.i32(4242);
    w.i32(1), size(5 + 4 + 12), w.str("Hat"), w.i32(1).f32(0.1f).f32(1.7f).f32(0.2f);
    w.i32(1), size(12), w.f32(1).f32(2).f32(3);
    w.i32(2), size(2 * 38);
    rigid_body(w, 1, {0.5f, 1.75f, -0.25f}, glm::angleAxis(0.5f, vec3(0, 1, 0)), 0.0004f, 1);
    rigid_body(w, 3, {0, 0, 0}, quat(1, 0, 0, 0), 0.0f, 0);
    w.i32(1), size(4 + 4 + 38), w.i32(9).i32(1);
    rigid_body(w, 9 << 16 | 1, {0, 1, 0}, quat(1, 0, 0, 0), 0.0f, 1);
    if (v41_layout) {
        w.i32(1), size(4 + 4 + 38 + 4 + 26), w.i32(20).i32(1);
        rigid_body(w, 21, {0, 2, 0}, quat(1, 0, 0, 0), 0.0f, 1);
        w.i32(1).i32(22).f32(0).f32(2).f32(0).f32(0.01f).i16(0).f32(0.0002f);
    }
    w.i32(2), size(2 * 26);
    for (int i = 0; i < 2; ++i) w.i32(1 << 16 | (i + 1)).f32(0).f32(1).f32(0).f32(0.014f).i16(0x0a).f32(0.0003f);
    w.i32(1), size(4 + 4 + 4 + 3 * 4), w.i32(5).i32(1).i32(3).f32(1).f32(2).f32(3);
    w.i32(0), size(0);
    w.u32(0).u32(0).f64(12.5).u64(1000).u64(1100).u64(1200);
    if (v41_layout) w.u32(1700000000).u32(123);
    w.i16(frame_params).i32(0);
    return w.bytes;
}

std::string frame_error(std::span<const std::uint8_t> payload, Version v) {
    Frame f;
    std::string error;
    return parse_frame(payload, v, f, error) ? "(parsed)" : error;
}

}  // namespace

TEST(NatNet, ReadsTheServerInfoMotiveSent) {
    ServerInfo info;
    std::string error;
    ASSERT_TRUE(parse_server_info(payload_of(capture::server_info), info, error)) << error;
    EXPECT_EQ(info.application, "Motive");
    EXPECT_EQ(info.application_version[0], 2);
    EXPECT_EQ(info.application_version[1], 1);
    EXPECT_EQ(info.version().major, 3);
    EXPECT_EQ(info.version().minor, 0);
    ASSERT_TRUE(info.has_connection_info);
    EXPECT_EQ(info.clock_frequency, 3312787u);
    EXPECT_EQ(info.data_port, 1511);
    EXPECT_TRUE(info.multicast);
    EXPECT_EQ(info.multicast_group[0], 239);
    EXPECT_EQ(info.multicast_group[3], 99);
    // Cut inside the connection fields: an error that says which.
    const auto p = payload_of(capture::server_info);
    EXPECT_FALSE(parse_server_info(p.first(273), info, error));
    EXPECT_NE(error.find("the data port"), std::string::npos) << error;
    EXPECT_FALSE(parse_server_info(p.first(100), info, error));
}

TEST(NatNet, ReadsTheModelDefinitionsMotiveSent) {
    ModelDefinitions m;
    std::string error;
    ASSERT_TRUE(parse_model_definitions(payload_of(capture::model_def), v3, m, error)) << error;
    EXPECT_EQ(m.datasets, 3u);  // the rigid body, its marker set, "all"
    EXPECT_TRUE(m.complete);
    ASSERT_EQ(m.rigid_bodies.size(), 1u);
    EXPECT_EQ(m.rigid_bodies[0].name, "RaceQuad");
    EXPECT_EQ(m.rigid_bodies[0].id, 2);
    EXPECT_EQ(m.rigid_bodies[0].parent, -1);
    EXPECT_EQ(m.rigid_bodies[0].offset, vec3(0.0f));
}

TEST(NatNet, ReadsTheFramesMotiveSent) {
    Frame f;
    std::string error;
    ASSERT_TRUE(parse_frame(payload_of(capture::frame), v3, f, error)) << error;
    // The values NaturalPoint's SampleClient printed for this frame (python_natnet's tests).
    EXPECT_EQ(f.number, 162734);
    EXPECT_EQ(f.marker_sets, 0u);
    ASSERT_EQ(f.rigid_bodies.size(), 1u);
    const RigidBody& b = f.rigid_bodies[0];
    EXPECT_EQ(b.id, 2);
    EXPECT_FLOAT_EQ(b.position.x, 0.1744466f);
    EXPECT_FLOAT_EQ(b.position.y, 1.4471314f);
    EXPECT_FLOAT_EQ(b.position.z, -0.7343040f);
    EXPECT_FLOAT_EQ(b.orientation.x, -0.05459423f);
    EXPECT_FLOAT_EQ(b.orientation.y, 0.5099482f);
    EXPECT_FLOAT_EQ(b.orientation.z, 0.04370357f);
    EXPECT_FLOAT_EQ(b.orientation.w, -0.8573577f);
    EXPECT_FLOAT_EQ(b.mean_error, 0.0005152203f);
    EXPECT_TRUE(b.tracking_valid);
    EXPECT_EQ(f.labeled_markers, 6u);
    EXPECT_DOUBLE_EQ(f.timestamp, 1356.1166666666666);
    EXPECT_EQ(f.mid_exposure, 1416497730518u);
    EXPECT_EQ(f.data_received, 1416497745808u);
    EXPECT_EQ(f.transmit, 1416497748722u);
    EXPECT_EQ(f.params, 0);

    ASSERT_TRUE(parse_frame(payload_of(capture::occluded_frame), v3, f, error)) << error;
    EXPECT_EQ(f.number, 269007);
    EXPECT_EQ(f.marker_sets, 2u);  // "FakeTree" and "all"
    ASSERT_EQ(f.rigid_bodies.size(), 1u);
    EXPECT_EQ(f.rigid_bodies[0].id, 7);
    EXPECT_EQ(f.labeled_markers, 4u);
    EXPECT_NEAR(f.timestamp, 8966.9, 1e-6);
}

TEST(NatNet, EveryCutOfACaptureIsAnErrorNotACrash) {
    for (const auto* packet : {&capture::frame, &capture::occluded_frame, &capture::model_def}) {
        const auto payload = payload_of(*packet);
        for (std::size_t n = 0; n < payload.size(); ++n) {
            std::string error;
            Frame f;
            ModelDefinitions m;
            const bool ok =
                packet == &capture::model_def ? parse_model_definitions(payload.first(n), v3, m, error) : parse_frame(payload.first(n), v3, f, error);
            EXPECT_FALSE(ok) << "cut at " << n;
            EXPECT_FALSE(error.empty()) << "cut at " << n;
        }
    }
    // A datagram shorter than its header says.
    Packet p;
    std::string error;
    std::vector<std::uint8_t> short_packet(capture::frame.begin(), capture::frame.end() - 10);
    EXPECT_FALSE(split_packet(short_packet, p, error));
    EXPECT_NE(error.find("says 332 bytes"), std::string::npos) << error;
    // Bytes after the payload (a stack padding datagrams) are not the packet's.
    std::vector<std::uint8_t> padded = capture::frame;
    padded.resize(padded.size() + 8, 0);
    ASSERT_TRUE(split_packet(padded, p, error)) << error;
    EXPECT_EQ(p.payload.size(), 332u);
}

TEST(NatNet, ReadsNatNet4FramesWithAndWithoutSectionSizes) {
    for (const bool sized : {false, true}) {
        SCOPED_TRACE(sized ? "4.1" : "4.0");
        const std::vector<std::uint8_t> payload = frame_payload(sized);
        Frame f;
        std::string error;
        ASSERT_TRUE(parse_frame(payload, sized ? v41 : v40, f, error)) << error;
        EXPECT_EQ(f.number, 4242);
        EXPECT_EQ(f.marker_sets, 1u);
        ASSERT_EQ(f.rigid_bodies.size(), 2u) << "the top-level bodies, not the skeleton's bone or the asset's";
        EXPECT_EQ(f.rigid_bodies[0].id, 1);
        EXPECT_EQ(f.rigid_bodies[0].position, vec3(0.5f, 1.75f, -0.25f));
        EXPECT_TRUE(f.rigid_bodies[0].tracking_valid);
        EXPECT_FALSE(f.rigid_bodies[1].tracking_valid);
        EXPECT_EQ(f.skeletons, 1u);
        EXPECT_EQ(f.labeled_markers, 2u);
        EXPECT_DOUBLE_EQ(f.timestamp, 12.5);
        EXPECT_EQ(f.transmit, 1200u);
        // The other layout does not read as this one.
        EXPECT_NE(frame_error(payload, sized ? v40 : v41), "(parsed)");
    }
    // Tracked models changed (params bit 1): the device asks for the names again.
    Frame f;
    std::string error;
    ASSERT_TRUE(parse_frame(frame_payload(true, 2), v41, f, error)) << error;
    EXPECT_TRUE(f.models_changed());
}

TEST(NatNet, BrokenFramesSayWhatIsWrong) {
    std::vector<std::uint8_t> p = frame_payload(true);
    EXPECT_NE(frame_error(p, {2, 9}).find("NatNet 2.9 is not read"), std::string::npos);
    // A 4.1 section whose size disagrees with its count.
    std::vector<std::uint8_t> bad_size = p;
    const std::size_t rigid_size_at = 4 + 4 + 4 + 4 + 4 + 12 + 4 + 4 + 12 + 4;  // after the rigid bodies' count
    std::int32_t size = 0;
    std::memcpy(&size, bad_size.data() + rigid_size_at, 4);
    ASSERT_EQ(size, 76);
    size = 80;
    std::memcpy(bad_size.data() + rigid_size_at, &size, 4);
    EXPECT_NE(frame_error(bad_size, v41).find("rigid bodies: 2 of 38 bytes in a section of 80"), std::string::npos) << frame_error(bad_size, v41);
    // The end-of-data marker is not 0.
    std::vector<std::uint8_t> bad_end = p;
    bad_end.back() = 7;
    EXPECT_NE(frame_error(bad_end, v41).find("the end of data is"), std::string::npos);
    // A count larger than the packet could hold.
    LittleEndian huge;
    huge.i32(1).i32(0).i32(0).i32(2000000);
    EXPECT_NE(frame_error(huge.bytes, v3).find("rigid bodies"), std::string::npos) << frame_error(huge.bytes, v3);
    // A tracked body whose quaternion is no rotation; a name without its NUL.
    LittleEndian zero_q;
    zero_q.i32(1).i32(0).i32(0).i32(1);
    rigid_body(zero_q, 1, {0, 0, 0}, quat(0, 0, 0, 0), 0, 1);
    EXPECT_NE(frame_error(zero_q.bytes, v3).find("quaternion has length"), std::string::npos) << frame_error(zero_q.bytes, v3);
    LittleEndian no_nul;
    no_nul.i32(1).i32(1);
    for (int i = 0; i < 300; ++i) no_nul.u8('a');
    EXPECT_NE(frame_error(no_nul.bytes, v3).find("without its NUL within 256 bytes"), std::string::npos) << frame_error(no_nul.bytes, v3);
}

TEST(NatNet, ReadsNatNet41ModelDefinitionsBySize) {
    // 4.1+: each dataset's size after its type, so kinds not laid out here are skipped; a
    // 4.2 rigid body carries a rotation offset this reader does not need.
    LittleEndian w;
    w.i32(3);
    LittleEndian plate;
    plate.i32(5).str("Plate1").f32(0.5f);  // whatever a force plate holds: skipped by size
    w.i32(3).i32(static_cast<std::int32_t>(plate.bytes.size())).append(plate.bytes);
    LittleEndian body;
    body.str("Glasses").i32(4).i32(-1).f32(0).f32(0.02f).f32(0).f32(0).f32(0).f32(0).f32(1);
    body.i32(1).f32(0).f32(0).f32(0).i32(0).str("Marker1");
    w.i32(1).i32(static_cast<std::int32_t>(body.bytes.size())).append(body.bytes);
    w.i32(0).i32(5).str("all").u8(0);  // a marker set, 5 bytes, skipped by its size
    ModelDefinitions m;
    std::string error;
    ASSERT_TRUE(parse_model_definitions(w.bytes, {4, 2}, m, error)) << error;
    EXPECT_EQ(m.datasets, 3u);
    ASSERT_EQ(m.rigid_bodies.size(), 1u);
    EXPECT_EQ(m.rigid_bodies[0].name, "Glasses");
    EXPECT_EQ(m.rigid_bodies[0].id, 4);
    EXPECT_FLOAT_EQ(m.rigid_bodies[0].offset.y, 0.02f);
    // Before 4.1 a force plate has no size: the reading stops there, keeping what came before.
    LittleEndian old;
    old.i32(2).i32(1).str("Hat").i32(5).i32(-1).f32(0).f32(0).f32(0).i32(0).i32(3).i32(1);
    ASSERT_TRUE(parse_model_definitions(old.bytes, v3, m, error)) << error;
    EXPECT_FALSE(m.complete);
    ASSERT_EQ(m.rigid_bodies.size(), 1u);
    EXPECT_EQ(m.rigid_bodies[0].name, "Hat");
}

TEST(NatNet, PosesComeInTheCaveFrame) {
    RigidBody b;
    b.position = {0.1f, 1.6f, -0.5f};
    b.orientation = glm::angleAxis(0.3f, vec3(0, 1, 0));
    RoomFrame room;  // Motive: y up, as the CAVE
    room.offset_m = {0.0f, 0.0f, 1.0f};
    Sample s = room_pose_sample(b.position, b.orientation, 1.0f, room);
    EXPECT_FLOAT_EQ(s.data.pose.position[1], 1.6f);
    EXPECT_FLOAT_EQ(s.data.pose.position[2], 0.5f);
    EXPECT_NEAR(s.data.pose.orientation[1], b.orientation.y, 1e-6f);
    room.z_up = true;  // Motive streaming z up: (x, y, z) is (x, z, -y)
    s = room_pose_sample(vec3(0.1f, 0.5f, 1.6f), quat(1, 0, 0, 0), 1.0f, room);
    EXPECT_FLOAT_EQ(s.data.pose.position[1], 1.6f);
    EXPECT_FLOAT_EQ(s.data.pose.position[2], 0.5f);
}

TEST(NatNet, TheConfigNamesWhatIsWrong) {
    const test::ConfigFile file("natnet.json");
    const auto write = [&](const std::string& json) { return file.write(json); };
    Options o = load_config(write("{}"));
    EXPECT_EQ(o.server, "127.0.0.1");
    EXPECT_EQ(o.multicast, "239.255.42.99");
    EXPECT_EQ(o.body_id, 1);
    o = load_config(write(R"({"server": "10.0.0.5", "mode": "unicast", "body": "Glasses", "up": "z"})"));
    EXPECT_TRUE(o.multicast.empty());
    EXPECT_EQ(o.body_name, "Glasses");
    EXPECT_FALSE(o.body_id);
    EXPECT_TRUE(o.room.z_up);
    const auto error = [&](const std::string& json) { return file.error(json, load_config); };
    EXPECT_NE(error(R"({"server": "motive.local"})").find("/server"), std::string::npos);
    EXPECT_NE(error(R"({"multicast_group": "10.0.0.1"})").find("a multicast address"), std::string::npos);
    EXPECT_NE(error(R"({"mode": "broadcast"})").find("/mode"), std::string::npos);
    EXPECT_NE(error(R"({"body": -3})").find("/body"), std::string::npos);
    EXPECT_NE(error(R"({"data_port": 70000})").find("/data_port"), std::string::npos);
    EXPECT_NE(error(R"({"up": "x"})").find("/up"), std::string::npos);
    EXPECT_NE(error(R"({"bdoy": 1})").find("bdoy"), std::string::npos);
    EXPECT_NE(error(R"({"body": 1})").find("no error"), std::string::npos);
}

// A Motive stand-in on loopback, in unicast: it answers NAT_CONNECT with the captured server
// info, NAT_REQUEST_MODELDEF with the captured model definitions, then streams the captured
// frame -- into the same socket code a real Motive's packets would reach.
TEST(NatNet, TheTrackerFollowsABodyByNameFromMotiveOverLoopback) {
    test::UdpPeer motive;
    ASSERT_TRUE(motive.open()) << "no loopback UDP socket";
    Options o;
    o.command_port = motive.port();
    o.multicast.clear();  // unicast
    o.body_id.reset();
    o.body_name = "RaceQuad";
    auto tracker = make_tracker("natnet.0", o);
    std::string error;
    ASSERT_TRUE(tracker->connect(error)) << error;
    test::CollectSamples sink;
    int connects = 0, model_requests = 0, keep_alives = 0;
    for (int i = 0; i < 200 && sink.samples.size() < 2; ++i) {
        ASSERT_EQ(tracker->read(sink, 0, 10'000'000).status, ReadStatus::ok);
        while (auto got = motive.receive()) {
            ASSERT_GE(got->size(), 4u);
            const int id = (*got)[0] | (*got)[1] << 8;
            if (id == 0) {
                ++connects;
                EXPECT_EQ(got->size(), 4u + 273u) << "the SDK 4 sample's connect";
                motive.reply(std::vector<std::uint8_t>{0x07, 0x00, 0x02, 0x00, 0x00, 0x00});  // a frame too short to read: counted
                motive.reply(capture::frame);  // before the server info: its layout is not known yet, dropped
                motive.reply(capture::server_info);
            } else if (id == 4) {
                ++model_requests;
                motive.reply(capture::model_def);
                motive.reply(capture::frame);
                motive.reply(capture::frame);
            } else if (id == 10) {
                ++keep_alives;
            }
        }
    }
    EXPECT_GE(connects, 1);
    EXPECT_GE(model_requests, 1);
    ASSERT_EQ(sink.samples.size(), 2u) << "the two frames after the names, not the one before the server info";
    const Sample& s = sink.samples[0];
    EXPECT_EQ(s.kind, SampleKind::pose);
    EXPECT_FLOAT_EQ(s.data.pose.position[0], 0.1744466f);
    EXPECT_FLOAT_EQ(s.data.pose.position[1], 1.4471314f);
    EXPECT_FLOAT_EQ(s.data.pose.position[2], -0.7343040f);
    EXPECT_NEAR(std::abs(s.data.pose.orientation[1]), 0.5099482f, 1e-5f);
    EXPECT_EQ(s.device_time, static_cast<Nanoseconds>(1356.1166666666666 * 1e9));
    tracker->disconnect();
    (void)keep_alives;  // sent once a second: this test is shorter
}

// Multicast, Motive's default: the frames come to the group's data port, which the tracker
// joins on the interface natnet.json names -- here loopback, where the kernel allows it.
TEST(NatNet, TheTrackerReadsFramesFromTheMulticastGroup) {
    test::UdpPeer motive;
    ASSERT_TRUE(motive.open());
    Options o;
    o.command_port = motive.port();
    o.multicast = "239.255.42.99";
    o.local_interface = "127.0.0.1";
    {
        test::UdpPeer probe;  // a free port for the data
        ASSERT_TRUE(probe.open());
        o.data_port = probe.port();
    }
    o.body_id = 2;
    auto tracker = make_tracker("natnet.0", o);
    std::string error;
    if (!tracker->connect(error)) GTEST_SKIP() << "this kernel does not join multicast groups on loopback: " << error;
    const int sender = ::socket(AF_INET, SOCK_DGRAM, 0);
    in_addr lo{};
    lo.s_addr = htonl(INADDR_LOOPBACK);
    ASSERT_EQ(::setsockopt(sender, IPPROTO_IP, IP_MULTICAST_IF, &lo, sizeof lo), 0);
    sockaddr_in group{};
    group.sin_family = AF_INET;
    group.sin_port = htons(o.data_port);
    ::inet_pton(AF_INET, o.multicast.c_str(), &group.sin_addr);
    test::CollectSamples sink;
    for (int i = 0; i < 100 && sink.samples.empty(); ++i) {
        ASSERT_EQ(tracker->read(sink, 0, 10'000'000).status, ReadStatus::ok);
        while (auto got = motive.receive())
            if ((*got)[0] == 0) motive.reply(capture::server_info);
        (void)::sendto(sender, capture::frame.data(), capture::frame.size(), 0, reinterpret_cast<const sockaddr*>(&group), sizeof group);
    }
    ::close(sender);
    ASSERT_FALSE(sink.samples.empty()) << "no frame through the group " << o.multicast << ":" << o.data_port;
    EXPECT_FLOAT_EQ(sink.samples[0].data.pose.position[1], 1.4471314f);
}

}  // namespace cave::natnet
