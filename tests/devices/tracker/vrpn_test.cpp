// The VRPN client against the bytes a stock vrpn_server sent (as vrpn-rs's codec test keeps
// them), against messages written out here word by word from vrpn_Connection.C's and
// vrpn_Tracker.C's layout, and the tracker device against a server stand-in over loopback TCP.
#include <gtest/gtest.h>

#include <fstream>

#include "cave/core/config.hpp"
#include "cave/tracker/vrpn.hpp"
#include "tracker_peers.hpp"

namespace cave::vrpn {
using test::BigEndian;

namespace {

// The first three messages a stock vrpn_server sent after the cookies, on a TCP-only
// connection: github.com/vrpn/vrpn-rs, src/codec.rs, individual_decode_one (BSL-1.0).
const std::vector<std::uint8_t> server_sender_0 = {0x00, 0x00, 0x00, 0x29, 0x5b, 0xeb, 0x33, 0x2e, 0x00, 0x0c, 0x58, 0xb1, 0x00, 0x00, 0x00, 0x00,
                                                   0xff, 0xff, 0xff, 0xff, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x0d, 0x56, 0x52, 0x50, 0x4e,
                                                   0x20, 0x43, 0x6f, 0x6e, 0x74, 0x72, 0x6f, 0x6c, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00};
const std::vector<std::uint8_t> server_sender_1 = {0x00, 0x00, 0x00, 0x25, 0x5b, 0xeb, 0x33, 0x2e, 0x00, 0x0c, 0x58, 0xb1, 0x00, 0x00,
                                                   0x00, 0x01, 0xff, 0xff, 0xff, 0xff, 0x00, 0x00, 0x00, 0x01, 0x00, 0x00, 0x00, 0x09,
                                                   0x54, 0x72, 0x61, 0x63, 0x6b, 0x65, 0x72, 0x30, 0x00, 0x00, 0x00, 0x00};
const std::vector<std::uint8_t> server_type_0 = {
    0x00, 0x00, 0x00, 0x41, 0x5b, 0xeb, 0x33, 0x2e, 0x00, 0x0c, 0x58, 0xb2, 0x00, 0x00, 0x00, 0x00, 0xff, 0xff, 0xff, 0xfe, 0x00, 0x00, 0x00, 0x02,
    0x00, 0x00, 0x00, 0x25, 0x56, 0x52, 0x50, 0x4e, 0x5f, 0x43, 0x6f, 0x6e, 0x6e, 0x65, 0x63, 0x74, 0x69, 0x6f, 0x6e, 0x5f, 0x47, 0x6f, 0x74, 0x5f,
    0x46, 0x69, 0x72, 0x73, 0x74, 0x5f, 0x43, 0x6f, 0x6e, 0x6e, 0x65, 0x63, 0x74, 0x69, 0x6f, 0x6e, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00};

// A message as vrpn_Endpoint::marshall_message lays it out.
std::vector<std::uint8_t> message(std::int32_t sender, std::int32_t type, const std::vector<std::uint8_t>& payload, std::uint32_t sec = 100,
                                  std::uint32_t usec = 250000) {
    BigEndian w;
    w.u32(static_cast<std::uint32_t>(24 + payload.size())).u32(sec).u32(usec).i32(sender).i32(type).u32(7);
    w.append(payload).pad_to(8);
    for (std::size_t i = 24 + payload.size(); i < w.bytes.size(); ++i) w.bytes[i] = 0xAA;  // padding is not zeroed by VRPN
    return w.bytes;
}

std::vector<std::uint8_t> description(std::int32_t id, std::int32_t kind, const std::string& name) {
    BigEndian p;
    p.u32(static_cast<std::uint32_t>(name.size() + 1)).str(name);
    return message(id, kind, p.bytes);
}

std::vector<std::uint8_t> pos_quat(std::int32_t sender, std::int32_t type, std::int32_t sensor, const double p[3], const double q[4]) {
    BigEndian w;
    w.i32(sensor).i32(sensor);  // vrpn_Tracker writes the sensor twice (the second, padding)
    for (int k = 0; k < 3; ++k) w.f64(p[k]);
    for (int k = 0; k < 4; ++k) w.f64(q[k]);
    return message(sender, type, w.bytes);
}

std::vector<std::uint8_t> concat(std::initializer_list<std::vector<std::uint8_t>> parts) {
    std::vector<std::uint8_t> out;
    for (const auto& p : parts) out.insert(out.end(), p.begin(), p.end());
    return out;
}

// Feeds a byte stream through framing and the tracker stream, as the device does.
struct Session {
    TrackerStream stream{"Tracker0", 0};
    std::vector<TrackerPose> poses;
    std::string error;
    bool feed(const std::vector<std::uint8_t>& bytes) {
        std::span<const std::uint8_t> rest(bytes);
        for (;;) {
            Message m;
            std::size_t used = 0;
            const FrameStatus s = next_message(rest, m, used, error);
            if (s == FrameStatus::need_more) {
                if (!rest.empty()) error = std::to_string(rest.size()) + " bytes left over";
                return rest.empty();
            }
            if (s == FrameStatus::malformed) return false;
            std::optional<TrackerPose> pose;
            if (!stream.handle(m, pose, error)) return false;
            if (pose) poses.push_back(*pose);
            rest = rest.subspan(used);
        }
    }
};

const double here[3] = {0.25, 1.65, -0.5}, turned[4] = {0.0, 0.38268343236, 0.0, 0.92387953251};

}  // namespace

TEST(Vrpn, TheCookieIsVrpn07s) {
    const std::string expected("vrpn: ver. 07.38  0\0\0\0\0\0", 24);
    EXPECT_EQ(client_cookie(), expected);
    const auto check = [](std::string text) {
        text.resize(24, '\0');
        return check_cookie(std::span(reinterpret_cast<const std::uint8_t*>(text.data()), text.size()));
    };
    EXPECT_EQ(check("vrpn: ver. 07.35  0"), "") << "another minor version is fine, as VRPN allows";
    EXPECT_EQ(check("vrpn: ver. 07.38  0"), "");
    EXPECT_NE(check("vrpn: ver. 06.09  0").find("VRPN version 06.09"), std::string::npos);
    EXPECT_NE(check("SSH-2.0-OpenSSH_9.2p1").find("not a VRPN server"), std::string::npos);
    EXPECT_NE(check("vrpn: ver. 07.38  9").find("logging mode"), std::string::npos);
}

TEST(Vrpn, AddressesAreDeviceAtHost) {
    Address a;
    std::string error;
    ASSERT_TRUE(parse_address("Tracker0@localhost", a, error)) << error;
    EXPECT_EQ(a.device, "Tracker0");
    EXPECT_EQ(a.host, "localhost");
    EXPECT_EQ(a.port, 3883);
    ASSERT_TRUE(parse_address("DTrack@tcp://10.0.0.7:3884", a, error)) << error;
    EXPECT_EQ(a.host, "10.0.0.7");
    EXPECT_EQ(a.port, 3884);
    ASSERT_TRUE(parse_address("Head@x-vrpn://tracker-pc", a, error)) << error;
    EXPECT_EQ(a.host, "tracker-pc");
    EXPECT_FALSE(parse_address("Tracker0", a, error));
    EXPECT_NE(error.find("DEVICE@HOST"), std::string::npos);
    EXPECT_FALSE(parse_address("Tracker0@host:99999", a, error));
    EXPECT_FALSE(parse_address("Tracker0@host:", a, error));
    EXPECT_FALSE(parse_address("Tracker0@", a, error));
}

TEST(Vrpn, ReadsTheDescriptionsAStockServerSent) {
    Session s;
    ASSERT_TRUE(s.feed(concat({server_sender_0, server_sender_1, server_type_0}))) << s.error;
    EXPECT_TRUE(s.stream.tracker_named()) << "sender 1 is Tracker0";
    Message m;
    std::size_t used = 0;
    std::string error;
    ASSERT_EQ(next_message(server_sender_1, m, used, error), FrameStatus::ok);
    EXPECT_EQ(used, 40u);
    EXPECT_EQ(m.seconds, 1542140718);
    EXPECT_EQ(m.microseconds, 809137);
    EXPECT_EQ(m.sender, 1);
    EXPECT_EQ(m.type, -1);
    EXPECT_EQ(m.payload.size(), 13u);
}

TEST(Vrpn, FollowsOneSensorsPositionReportsByName) {
    Session s;
    const double elsewhere[3] = {9, 9, 9};
    ASSERT_TRUE(s.feed(concat({
        server_sender_0, server_sender_1, server_type_0, description(2, -1, "Wand"),  // another device
        description(7, -2, "vrpn_Tracker Pos_Quat"), description(8, -2, "vrpn_Tracker Velocity"),
        pos_quat(1, 7, 0, here, turned),  // Tracker0, sensor 0: ours
        pos_quat(1, 7, 1, elsewhere, turned),  // another sensor
        pos_quat(2, 7, 0, elsewhere, turned),  // another device
        message(1, 8, std::vector<std::uint8_t>(72, 0)),  // a velocity report
        message(1, -3, {0x31, 0x00}),  // a UDP description: not for a TCP client
    }))) << s.error;
    ASSERT_EQ(s.poses.size(), 1u);
    EXPECT_EQ(s.poses[0].position[1], 1.65);
    EXPECT_EQ(s.poses[0].quaternion[1], turned[1]);
    EXPECT_EQ(s.poses[0].quaternion[3], turned[3]);
    // Reports before their names are described are nobody's.
    Session early;
    ASSERT_TRUE(early.feed(pos_quat(1, 7, 0, here, turned))) << early.error;
    EXPECT_TRUE(early.poses.empty());
}

TEST(Vrpn, MalformedMessagesSayWhatIsWrong) {
    const auto error_of = [](const std::vector<std::uint8_t>& bytes) {
        Session s;
        if (!s.feed(concat({server_sender_1, description(7, -2, "vrpn_Tracker Pos_Quat"), bytes}))) return s.error;
        return std::string("(read)");
    };
    EXPECT_NE(error_of(message(1, 7, std::vector<std::uint8_t>(63, 0))).find("63 bytes, expected 64"), std::string::npos);
    const double nan3[3] = {0, std::nan(""), 0}, zero_q[4] = {0, 0, 0, 0};
    EXPECT_NE(error_of(pos_quat(1, 7, 0, nan3, turned)).find("a position report at"), std::string::npos);
    EXPECT_NE(error_of(pos_quat(1, 7, 0, here, zero_q)).find("not a rotation"), std::string::npos);
    BigEndian too_long;
    too_long.u32(70000).u32(0).u32(0).u32(0).u32(0).u32(0);
    EXPECT_NE(error_of(too_long.bytes).find("a message length of 70000"), std::string::npos);
    BigEndian too_short;
    too_short.u32(10).u32(0).u32(0).u32(0).u32(0).u32(0);
    EXPECT_NE(error_of(too_short.bytes).find("a message length of 10"), std::string::npos);
    BigEndian unterminated;
    unterminated.u32(4).u8('a').u8('b').u8('c').u8('d');
    EXPECT_NE(error_of(message(3, -1, unterminated.bytes)).find("no NUL"), std::string::npos);
    BigEndian overlong;
    overlong.u32(200);
    EXPECT_NE(error_of(message(3, -2, overlong.bytes)).find("naming 200 bytes"), std::string::npos);
    // Every cut of a message is "more to come", never a misreading.
    const std::vector<std::uint8_t> whole = pos_quat(1, 7, 0, here, turned);
    for (std::size_t n = 0; n < whole.size(); ++n) {
        Message m;
        std::size_t used = 0;
        std::string error;
        EXPECT_EQ(next_message(std::span(whole).first(n), m, used, error), FrameStatus::need_more) << n;
    }
}

TEST(Vrpn, TheConfigNamesWhatIsWrong) {
    const test::ConfigFile file("vrpn.json");
    const auto write = [&](const std::string& json) { return file.write(json); };
    Options o = load_config(write(R"({"tracker": "Head@tcp://10.1.1.2:3900", "sensor": 2, "up": "z"})"));
    EXPECT_EQ(o.address.device, "Head");
    EXPECT_EQ(o.address.port, 3900);
    EXPECT_EQ(o.sensor, 2);
    EXPECT_TRUE(o.room.z_up);
    o = load_config(write("{}"));
    EXPECT_EQ(o.address.device, "Tracker0");
    EXPECT_EQ(o.address.host, "localhost");
    const auto error = [&](const std::string& json) { return file.error(json, load_config); };
    EXPECT_NE(error(R"({"tracker": "Tracker0"})").find("/tracker"), std::string::npos);
    EXPECT_NE(error(R"({"sensor": -1})").find("/sensor"), std::string::npos);
    EXPECT_NE(error(R"({"up": "x"})").find("/up"), std::string::npos);
}

// A VRPN server stand-in on loopback TCP: its cookie, its descriptions (the stock server's
// bytes, then the tracker's type), position reports split at awkward places, then it hangs up.
TEST(Vrpn, TheTrackerStreamsPosesFromAServerOverLoopback) {
    test::TcpPeer server;
    ASSERT_TRUE(server.listen());
    Options o;
    o.address = {"Tracker0", "127.0.0.1", server.port()};
    o.room.offset_m = {0.0f, 0.0f, 1.0f};
    auto tracker = make_tracker("vrpn.0", o);
    std::string error;
    ASSERT_TRUE(tracker->connect(error)) << error;
    ASSERT_TRUE(server.accept());
    const std::vector<std::uint8_t> cookie = server.receive(24);
    EXPECT_EQ(std::string(cookie.begin(), cookie.end()), client_cookie());
    server.send(std::string("vrpn: ver. 07.35  0\0\0\0\0\0", 24));
    const std::vector<std::uint8_t> stream = concat({server_sender_0, server_sender_1, server_type_0, description(7, -2, "vrpn_Tracker Pos_Quat"),
                                                     pos_quat(1, 7, 0, here, turned), pos_quat(1, 7, 0, here, turned)});
    test::CollectSamples sink;
    // In three pieces: inside a header, inside a payload, the rest.
    const std::size_t cuts[] = {0, 30, stream.size() - 40, stream.size()};
    for (int piece = 0; piece < 3; ++piece) {
        server.send(std::vector<std::uint8_t>(stream.begin() + static_cast<std::ptrdiff_t>(cuts[piece]),
                                              stream.begin() + static_cast<std::ptrdiff_t>(cuts[piece + 1])));
        for (int i = 0; i < 5; ++i) ASSERT_EQ(tracker->read(sink, 0, 20'000'000).status, ReadStatus::ok);
    }
    ASSERT_EQ(sink.samples.size(), 2u);
    const Sample& s = sink.samples[0];
    EXPECT_FLOAT_EQ(s.data.pose.position[0], 0.25f);
    EXPECT_FLOAT_EQ(s.data.pose.position[1], 1.65f);
    EXPECT_FLOAT_EQ(s.data.pose.position[2], 0.5f) << "-0.5 m, the room's origin 1 m along the CAVE's z";
    EXPECT_NEAR(std::abs(s.data.pose.orientation[1]), 0.38268343f, 1e-6f);
    EXPECT_EQ(s.device_time, 100'250'000'000) << "the server's clock: 100 s and 250000 us";
    server.close_connection();
    ReadResult r;
    for (int i = 0; i < 20 && r.status == ReadStatus::ok; ++i) r = tracker->read(sink, 0, 20'000'000);
    EXPECT_EQ(r.status, ReadStatus::lost);
    EXPECT_NE(r.error.find("closed the connection"), std::string::npos) << r.error;
}

TEST(Vrpn, AServerThatIsNotVrpnOrNotThereIsAClearError) {
    test::TcpPeer server;
    ASSERT_TRUE(server.listen());
    Options o;
    o.address = {"Tracker0", "127.0.0.1", server.port()};
    auto tracker = make_tracker("vrpn.0", o);
    std::string error;
    ASSERT_TRUE(tracker->connect(error)) << error;
    ASSERT_TRUE(server.accept());
    server.send(std::string("SSH-2.0-OpenSSH_9.2p1 Debian-2\r\n"));
    test::CollectSamples sink;
    ReadResult r;
    for (int i = 0; i < 20 && r.status == ReadStatus::ok; ++i) r = tracker->read(sink, 0, 20'000'000);
    EXPECT_EQ(r.status, ReadStatus::lost);
    EXPECT_NE(r.error.find("not a VRPN server"), std::string::npos) << r.error;
    // Nobody listening: connect says so.
    std::uint16_t port = 0;
    {
        test::TcpPeer gone;
        ASSERT_TRUE(gone.listen());
        port = gone.port();
    }
    o.address.port = port;
    auto nobody = make_tracker("vrpn.0", o);
    EXPECT_FALSE(nobody->connect(error));
    EXPECT_NE(error.find("VRPN server Tracker0@127.0.0.1:" + std::to_string(port)), std::string::npos) << error;
}

}  // namespace cave::vrpn
