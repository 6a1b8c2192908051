// The DTrack parser against a frame laid out as the protocol describes and broken ones,
// and the tracker device against datagrams sent over UDP on this machine -- the bytes a
// DTrack controller would send, into the same socket code.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <fstream>
#include <thread>

#include "cave/tracker/dtrack.hpp"
#include "test_paths.hpp"
#include "tracker_peers.hpp"

using namespace cave;

namespace {

// A frame as DTrack sends it (a body 326.8 mm along x, turned; a marker line the parser
// skips), CR LF line ends.
const std::string example =
    "fr 21753\r\n"
    "ts 39596.024831\r\n"
    "6dcal 1\r\n"
    "6d 1 [0 1.000][326.848 -8.977 -9.060][-0.657386 0.752891 0.024185 -0.750977 -0.649954 0.116503 0.103452 0.051294 0.993316]\r\n"
    "3d 1 [88 1.000][326.848 -8.977 -9.060]\r\n";

std::string parse_error(const std::string& datagram) {
    DTrackFrame f;
    std::string error;
    return parse_dtrack(datagram, f, error) ? "(parsed)" : error;
}

void send_udp(std::uint16_t port, const std::string& datagram) {
    test::UdpPeer from;
    ASSERT_TRUE(from.open());
    from.send_to(port, std::vector<std::uint8_t>(datagram.begin(), datagram.end()));
}

}  // namespace

TEST(DTrack, ParsesAFrameOfBodies) {
    DTrackFrame f;
    std::string error;
    ASSERT_TRUE(parse_dtrack(example, f, error)) << error;
    EXPECT_EQ(f.frame, 21753u);
    EXPECT_DOUBLE_EQ(f.timestamp, 39596.024831);
    ASSERT_EQ(f.bodies.size(), 1u);
    const DTrackBody& b = f.bodies[0];
    EXPECT_EQ(b.id, 0);
    EXPECT_FLOAT_EQ(b.quality, 1.0f);
    EXPECT_FLOAT_EQ(b.position_mm.x, 326.848f);
    EXPECT_FLOAT_EQ(b.position_mm.z, -9.060f);
    // Column by column: the first three numbers are the body's x axis in the room.
    EXPECT_FLOAT_EQ(b.rotation[0][1], 0.752891f);
    EXPECT_FLOAT_EQ(b.rotation[2][2], 0.993316f);
    EXPECT_NEAR(glm::determinant(b.rotation), 1.0f, 1e-3f) << "a rotation (to the six digits sent)";
    // Older DTrack: three Euler angles after x y z; no bodies; LF only.
    ASSERT_TRUE(parse_dtrack("fr 7\n6d 2 [3 0.5][1 2 3 10 20 30][1 0 0 0 1 0 0 0 1] [4 1.0][0 0 0][1 0 0 0 1 0 0 0 1]\n", f, error)) << error;
    ASSERT_EQ(f.bodies.size(), 2u);
    EXPECT_EQ(f.bodies[0].id, 3);
    EXPECT_EQ(f.bodies[0].position_mm, vec3(1, 2, 3));
    EXPECT_EQ(f.bodies[1].id, 4);
    ASSERT_TRUE(parse_dtrack("fr 8\r\n6d 0\r\n", f, error)) << error;
    EXPECT_TRUE(f.bodies.empty());
}

TEST(DTrack, BrokenFramesAreErrorsThatSayWhere) {
    EXPECT_NE(parse_error("fr x\n").find("line 1 (\"fr\"): expected an integer"), std::string::npos);
    EXPECT_NE(parse_error("fr 1\n6d 1 [0 1.0][1 2 3][1 0 0 0 1 0 0 0]\n").find("line 2 (\"6d\"): a block of 8 numbers, expected 9"),
              std::string::npos);
    EXPECT_NE(parse_error("6d 1 [0 1.0][1 2 3 4][1 0 0 0 1 0 0 0 1]").find("location block of 4"), std::string::npos);
    EXPECT_NE(parse_error("6d 2 [0 1.0][1 2 3][1 0 0 0 1 0 0 0 1]").find("expected '['"), std::string::npos);  // one body short
    EXPECT_NE(parse_error("6d 1 [0 1.0][1 2 3][1 0 0 0 1 0 0 0 1 5]").find("more than 9"), std::string::npos);
    EXPECT_NE(parse_error("6d 1 [0 1.0][1 2 nan][1 0 0 0 1 0 0 0 1]").find("expected a number"), std::string::npos);
    EXPECT_NE(parse_error("6d 99999999").find("bodies"), std::string::npos);
    EXPECT_NE(parse_error("6d 1 [0 1.0").find("line 1"), std::string::npos);
    EXPECT_NE(parse_error("6d 1 [0 1.0][1e300 2 3][1 0 0 0 1 0 0 0 1]").find("a position of"), std::string::npos);
    EXPECT_NE(parse_error("6d 1 [0 7.0][1 2 3][1 0 0 0 1 0 0 0 1]").find("quality"), std::string::npos);
    EXPECT_NE(parse_error("6d 1 [0 1.0][1 2 3][1 0 0 0 100 0 0 0 1]").find("rotation matrix entry"), std::string::npos);
    EXPECT_EQ(parse_error(std::string("6d 1 [0 1.0][1 2 3][1 0 0 0 1 0 0 0 1]\n\0\0\0", 42)), "(parsed)");  // trailing NULs: a line of no kind
}

TEST(DTrack, PosesComeInTheCaveFrame) {
    DTrackBody b;
    b.quality = 0.8f;
    b.position_mm = {100.0f, 2000.0f, 1500.0f};  // z up: 1.5 m high, 2 m along the room's y
    DTrackOptions o;
    o.offset_m = {0.0f, 0.0f, 0.5f};
    const Sample s = dtrack_pose_sample(b, o);
    EXPECT_FLOAT_EQ(s.data.pose.position[0], 0.1f);
    EXPECT_FLOAT_EQ(s.data.pose.position[1], 1.5f);
    EXPECT_FLOAT_EQ(s.data.pose.position[2], -2.0f + 0.5f);
    EXPECT_FLOAT_EQ(s.data.pose.confidence, 0.8f);
    // The body's up (room z) is the CAVE's up (y).
    const auto& q = s.data.pose.orientation;
    const vec3 up = quat(q[3], q[0], q[1], q[2]) * vec3(0, 0, 1);
    EXPECT_NEAR(up.y, 1.0f, 1e-6f);
    o.z_up = false;
    EXPECT_FLOAT_EQ(dtrack_pose_sample(b, o).data.pose.position[1], 2.0f);
}

TEST(DTrack, TheTrackerStreamsTheBodyItIsToldToFromUdpDatagrams) {
    DTrackOptions o;
    o.port = static_cast<std::uint16_t>(40000 + ::getpid() % 20000);
    o.body = 4;
    auto tracker = make_dtrack_tracker("dtrack.0", o);
    std::string error;
    ASSERT_TRUE(tracker->connect(error)) << error;
    test::CollectSamples sink;
    send_udp(o.port, "fr 1\n6d 2 [3 1.0][0 0 0][1 0 0 0 1 0 0 0 1][4 0.9][1000 0 1700][1 0 0 0 1 0 0 0 1]\n");
    send_udp(o.port, "not dtrack at all");
    send_udp(o.port, "fr 2\n6d 1 [3 1.0][0 0 0][1 0 0 0 1 0 0 0 1]\n");  // body 4 not seen: nothing
    send_udp(o.port, "fr 3\nts 10.5\n6d 1 [4 0.7][1100 0 1700][1 0 0 0 1 0 0 0 1]\n");
    for (int i = 0; i < 50 && sink.samples.size() < 2; ++i) ASSERT_EQ(tracker->read(sink, 0, 20'000'000).status, ReadStatus::ok);
    ASSERT_EQ(sink.samples.size(), 2u);
    EXPECT_FLOAT_EQ(sink.samples[0].data.pose.position[0], 1.0f);
    EXPECT_FLOAT_EQ(sink.samples[0].data.pose.position[1], 1.7f);
    EXPECT_FLOAT_EQ(sink.samples[0].data.pose.confidence, 0.9f);
    EXPECT_EQ(sink.samples[0].device_time, -1);
    EXPECT_FLOAT_EQ(sink.samples[1].data.pose.position[0], 1.1f);
    EXPECT_EQ(sink.samples[1].device_time, 10'500'000'000);

    // A second listener on the same port is a clear error, not a crash.
    auto second = make_dtrack_tracker("dtrack.1", o);
    std::string busy;
    EXPECT_FALSE(second->connect(busy));
    EXPECT_NE(busy.find("cannot listen on UDP port " + std::to_string(o.port)), std::string::npos) << busy;
    tracker->disconnect();
}

TEST(DTrack, ConfigFieldsAreChecked) {
    const auto dir = test::output_dir("dtrack_config");
    auto error_of = [&](const std::string& text) -> std::string {
        std::ofstream(dir / "dtrack.json") << text;
        try {
            load_dtrack_config(dir / "dtrack.json");
        } catch (const ConfigError& e) {
            return e.what();
        }
        return "(loaded)";
    };
    EXPECT_EQ(error_of(R"({"port": 5001, "body": 2, "up": "y", "offset": [0, 0, 1]})"), "(loaded)");
    EXPECT_NE(error_of(R"({"port": 70000})").find("dtrack.json: /port"), std::string::npos);
    EXPECT_NE(error_of(R"({"up": "x"})").find("/up"), std::string::npos);
    EXPECT_NE(error_of(R"({"bodies": 2})").find("bodies"), std::string::npos);
    const DTrackOptions o = load_dtrack_config(test::content("devices/dtrack.json"));
    EXPECT_EQ(o.port, 5000);
    EXPECT_TRUE(o.z_up);
}
