// The network trackers through the cave program: `cave record --devices natnet.0` and
// `vrpn.0` recording what a Motive or a VRPN server stand-in sends over loopback (the
// captured Motive packets; a VRPN server's bytes written out by hand), and the recording
// replayed with that tracker as the head (`--head-source natnet|vrpn`).
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <thread>

#include "cave_cli.hpp"
#include "natnet_captures.hpp"
#include "test_paths.hpp"
#include "tracker_peers.hpp"
#include "xvfb.hpp"

namespace {

using cave::test::run_cave;
namespace fs = std::filesystem;

// `cave record --devices ID` for `seconds`, while `serve` plays the tracker's server until
// told to stop; the recording's ID/pose message count (-1: no such stream) and its file.
struct Recorded {
    int poses = -1;
    std::string file, log;
};
template <class Serve>
Recorded record_tracker(const std::string& name, const std::string& id, const std::string& config, Serve serve) {
    const auto out = cave::test::output_dir(name);
    std::filesystem::create_directories(out / "content" / "devices");
    std::ofstream(out / "content" / "devices" / (id.substr(0, id.find('.')) + ".json")) << config;
    Recorded r;
    r.file = (out / "tracker.mcap").string();
    std::atomic<bool> done{false};
    std::thread server([&] { serve(done); });
    FILE* recorder = popen((std::string(CAVE_BINARY) + " record --devices " + id + " --duration 3 --content " + (out / "content").string() +
                            " --out " + r.file + " 2>&1")
                               .c_str(),
                           "r");
    if (recorder) {
        char buf[256];
        while (std::fgets(buf, sizeof buf, recorder)) r.log += buf;
    }
    const int status = recorder ? pclose(recorder) : -1;
    done = true;
    server.join();
    EXPECT_EQ(status, 0) << r.log;
    const auto info = run_cave("replay-info " + r.file + " --json", false);
    EXPECT_EQ(info.status, 0) << info.output;
    if (info.status != 0) return r;
    const auto summary = nlohmann::json::parse(info.output);
    for (const auto& c : summary["streams"])
        if (c["channel"] == id + "/pose") r.poses = c["messages"].get<int>();
    return r;
}

// The recording replayed with the tracker as the head: where the session put it.
nlohmann::json replay_with_head(const Recorded& r, const std::string& source) {
    const auto run = run_cave("run --replay " + r.file + " --head-source " + source + " --no-render --json", false);
    EXPECT_EQ(run.status, 0) << run.output;
    return run.status == 0 ? nlohmann::json::parse(run.output) : nlohmann::json{};
}

std::vector<std::uint8_t> vrpn_message(std::int32_t sender, std::int32_t type, const std::vector<std::uint8_t>& payload) {
    cave::test::BigEndian w;
    w.u32(static_cast<std::uint32_t>(24 + payload.size())).u32(1).u32(0).i32(sender).i32(type).u32(0).append(payload).pad_to(8);
    return w.bytes;
}

std::vector<std::uint8_t> vrpn_name(std::int32_t id, std::int32_t kind, const std::string& name) {
    cave::test::BigEndian p;
    p.u32(static_cast<std::uint32_t>(name.size() + 1)).str(name);
    return vrpn_message(id, kind, p.bytes);
}

}  // namespace

TEST(CliTrackers, RecordsAMotiveRigidBodyAndReplaysItAsTheHead) {
    cave::test::UdpPeer motive;
    ASSERT_TRUE(motive.open());
    const std::string config = R"({"server": "127.0.0.1", "command_port": )" + std::to_string(motive.port()) +
                               R"(, "mode": "unicast", "body": "RaceQuad", "offset": [0, 0.2, 0]})";
    const Recorded r = record_tracker("cli_record_natnet", "natnet.0", config, [&](const std::atomic<bool>& done) {
        bool connected = false;
        while (!done) {
            while (auto got = motive.receive()) {
                const int id = (*got)[0] | (*got)[1] << 8;
                if (id == 0) motive.reply(cave::test::natnet_capture::server_info);
                if (id == 4) {
                    motive.reply(cave::test::natnet_capture::model_def);
                    connected = true;
                }
            }
            if (connected) motive.reply(cave::test::natnet_capture::frame);  // 60 Hz, to the client's command socket
            std::this_thread::sleep_for(std::chrono::milliseconds(16));
        }
    });
    EXPECT_GT(r.poses, 60) << r.log;
    const auto j = replay_with_head(r, "natnet");
    EXPECT_EQ(j["actions"]["head_channel"], "natnet.0.pose");
    EXPECT_TRUE(j["actions"]["head_tracked"].get<bool>());
    // RaceQuad at 1.447 m up in Motive's frame (y up), its origin 0.2 m above the CAVE's.
    EXPECT_NEAR(j["actions"]["head_position"][1].get<double>(), 1.4471314 + 0.2, 1e-3) << j["actions"].dump();
    EXPECT_NEAR(j["actions"]["head_position"][0].get<double>(), 0.1744466, 1e-3);
}

TEST(CliTrackers, RecordsAVrpnTrackerAndReplaysItAsTheHead) {
    cave::test::TcpPeer server;
    ASSERT_TRUE(server.listen());
    const std::string config = R"({"tracker": "Tracker0@127.0.0.1:)" + std::to_string(server.port()) + R"(", "sensor": 1})";
    const Recorded r = record_tracker("cli_record_vrpn", "vrpn.0", config, [&](const std::atomic<bool>& done) {
        if (!server.accept(5000)) return;
        server.send(std::string("vrpn: ver. 07.35  0\0\0\0\0\0", 24));
        (void)server.receive(24);
        cave::test::BigEndian report;
        report.i32(1).i32(1).f64(-0.4).f64(1.72).f64(0.3).f64(0).f64(0).f64(0).f64(1);
        server.send(vrpn_name(0, -1, "VRPN Control"));
        server.send(vrpn_name(3, -1, "Tracker0"));
        server.send(vrpn_name(5, -2, "vrpn_Tracker Pos_Quat"));
        while (!done) {
            server.send(vrpn_message(3, 5, report.bytes));
            std::this_thread::sleep_for(std::chrono::milliseconds(16));
        }
    });
    EXPECT_GT(r.poses, 60) << r.log;
    const auto j = replay_with_head(r, "vrpn");
    EXPECT_EQ(j["actions"]["head_channel"], "vrpn.0.pose");
    EXPECT_NEAR(j["actions"]["head_position"][1].get<double>(), 1.72, 1e-3) << j["actions"].dump();
    EXPECT_NEAR(j["actions"]["head_position"][0].get<double>(), -0.4, 1e-3);
    // The replay needs the stream it follows.
    const auto wrong = run_cave("run --replay " + r.file + " --head-source natnet --no-render --json");
    EXPECT_EQ(wrong.status, 2);
    EXPECT_NE(wrong.output.find("no natnet.0/pose stream"), std::string::npos) << wrong.output;
}

// A live session in a window (under Xvfb): the head is the VRPN tracker's, as it streams.
TEST(CliTrackers, ALiveSessionFollowsTheVrpnTrackersHead) {
    cave::test::Xvfb x;
    cave::test::TcpPeer server;
    ASSERT_TRUE(server.listen());
    const auto out = cave::test::output_dir("cli_live_vrpn");
    fs::create_directories(out / "content" / "devices");
    std::ofstream(out / "content" / "devices" / "vrpn.json") << R"({"tracker": "Tracker0@127.0.0.1:)" << server.port() << R"("})";
    std::atomic<bool> done{false};
    std::thread serve([&] {
        if (!server.accept(30000)) return;
        server.send(std::string("vrpn: ver. 07.35  0\0\0\0\0\0", 24));
        (void)server.receive(24);
        cave::test::BigEndian report;
        report.i32(0).i32(0).f64(0.35).f64(1.55).f64(-0.2).f64(0).f64(0).f64(0).f64(1);
        server.send(vrpn_name(1, -1, "Tracker0"));
        server.send(vrpn_name(2, -2, "vrpn_Tracker Pos_Quat"));
        while (!done) {
            server.send(vrpn_message(1, 2, report.bytes));
            std::this_thread::sleep_for(std::chrono::milliseconds(16));
        }
    });
    // Content with the device's config: the rest of the bundled content beside it.
    for (const auto& e : fs::directory_iterator(CAVE_CONTENT_DIR))
        if (e.path().filename() != "devices") fs::create_symlink(e.path(), out / "content" / e.path().filename());
    const auto r = run_cave("run --window --devices vrpn.0 --head-source vrpn --frames 60 --no-records --json --content " +
                                (out / "content").string() + " --out " + (out / "run").string(),
                            false);
    done = true;
    serve.join();
    ASSERT_EQ(r.status, 0) << r.output;
    const auto j = nlohmann::json::parse(r.output);
    EXPECT_EQ(j["actions"]["head_channel"], "vrpn.0.pose");
    EXPECT_NEAR(j["actions"]["head_position"][0].get<double>(), 0.35, 1e-3) << j["actions"].dump();
    EXPECT_NEAR(j["actions"]["head_position"][1].get<double>(), 1.55, 1e-3);
}
