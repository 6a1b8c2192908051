// The depth commands as a user runs them: cave depth-head on the real Kinect frames,
// cave calibrate-depth, cave depth-sim, and cave run --head-source kinect over a recording
// of the synthetic Kinect.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <gtest/gtest.h>
#include <set>
#include <atomic>

#include <chrono>
#include <thread>

#include <array>
#include <cmath>
#include <iterator>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "cave_cli.hpp"
#include "test_paths.hpp"

namespace {

using Result = cave::test::CliResult;
using cave::test::run_cave;

std::string skeltrack(const std::string& name) { return cave::test::shared_data("depth/skeltrack/" + name).string(); }

}  // namespace

TEST(CliDepth, DepthHeadPrintsTheHeadsAsJson) {
    const auto out = cave::test::output_dir("cli_depth_head");
    // One fist raised high (image right): the head, not the fist.
    const Result r = run_cave("depth-head --frame " + skeltrack("depth-data-1038901490") +
                                  " --size 640x480 --format u16mm --intrinsics 525,525,319.5,239.5 --json --png " + (out / "heads.png").string(),
                              false);
    ASSERT_EQ(r.status, 0) << r.output;
    const auto j = nlohmann::json::parse(r.output);
    ASSERT_EQ(j["heads"].size(), 1u);
    const auto& h = j["heads"][0];
    EXPECT_NEAR(h["pixel"][0].get<double>(), 310, 20);
    EXPECT_NEAR(h["pixel"][1].get<double>(), 155, 20);
    EXPECT_NEAR(h["position"][2].get<double>(), 1.3, 0.15);
    EXPECT_GT(h["confidence"].get<double>(), 0.8);
    EXPECT_TRUE(std::filesystem::exists(out / "heads.png"));

    // With extrinsics: the CAVE frame (a level camera 2.5 m in front at 1.4 m).
    {
        std::ofstream f(out / "camera.json");
        f << R"({"position": [0, 1.4, 2.5], "look_at": [0, 1.4, 0]})";
    }
    const Result cave_frame =
        run_cave("depth-head --frame " + skeltrack("depth-data-1064898470") + " --extrinsics " + (out / "camera.json").string() + " --json", false);
    ASSERT_EQ(cave_frame.status, 0) << cave_frame.output;
    const auto c = nlohmann::json::parse(cave_frame.output)["heads"][0]["position"];
    EXPECT_NEAR(c[1].get<double>(), 1.6, 0.06);
    EXPECT_NEAR(c[2].get<double>(), 1.23, 0.1);

    // --lens: a lens file as calibrate-intrinsics writes it. Without distortion it is the
    // pinhole of --intrinsics exactly; with barrel distortion the head's ray is bent back
    // outwards (this head is near the image's centre: millimetres).
    auto head_with_lens = [&](const std::string& distortion) {
        std::ofstream(out / "lens.json") << R"({"fx": 525, "fy": 525, "cx": 319.5, "cy": 239.5, "distortion": )" << distortion << "}";
        const Result l =
            run_cave("depth-head --frame " + skeltrack("depth-data-1038901490") + " --lens " + (out / "lens.json").string() + " --json", false);
        EXPECT_EQ(l.status, 0) << l.output;
        return nlohmann::json::parse(l.output)["heads"][0];
    };
    EXPECT_EQ(head_with_lens("[0, 0, 0, 0, 0]")["position"], h["position"]);
    const auto bent = head_with_lens("[-0.25, 0.12, 0, 0, 0]")["position"];
    const double moved = std::hypot(bent[0].get<double>() - h["position"][0].get<double>(), bent[1].get<double>() - h["position"][1].get<double>());
    EXPECT_GT(moved, 0.0005);
    EXPECT_LT(moved, 0.05);
}

TEST(CliDepth, DepthHeadRefusesBadInputClearly) {
    const auto out = cave::test::output_dir("cli_depth_head_bad");
    {
        std::ofstream f(out / "short.raw", std::ios::binary);
        f << std::string(1000, '\0');
    }
    Result r = run_cave("depth-head --frame " + (out / "short.raw").string());
    EXPECT_EQ(r.status, 1);
    EXPECT_NE(r.output.find("short.raw"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("truncated"), std::string::npos) << r.output;
    EXPECT_EQ(run_cave("depth-head --frame " + (out / "missing.raw").string()).status, 1);
    EXPECT_EQ(run_cave("depth-head --frame x --format rgb").status, 2);
    EXPECT_EQ(run_cave("depth-head --frame x --intrinsics 1,2,3").status, 2);
    EXPECT_EQ(run_cave("depth-head --frame x --intrinsics 1,2,3,4 --lens lens.json").status, 2);
    r = run_cave("depth-head --frame x --lens " + (out / "no-lens.json").string());
    EXPECT_EQ(r.status, 1);
    EXPECT_NE(r.output.find("no-lens.json"), std::string::npos) << r.output;
    {
        std::ofstream f(out / "bad-lens.json");
        f << R"({"fx": 525, "fy": 525, "cx": 319.5, "cy": 239.5, "distortion": [-0.2]})";
    }
    r = run_cave("depth-head --frame x --lens " + (out / "bad-lens.json").string());
    EXPECT_EQ(r.status, 1);
    EXPECT_NE(r.output.find("bad-lens.json: /distortion"), std::string::npos) << r.output;
    EXPECT_EQ(run_cave("depth-sim --ignore-lens").status, 2);
    EXPECT_EQ(run_cave("depth-head").status, 2);
    {
        std::ofstream f(out / "bad-pose.json");
        f << R"({"position": [0, 1, 0], "look_at": [0, 1, 0]})";
    }
    r = run_cave("depth-head --frame " + skeltrack("depth-data-1028894671") + " --extrinsics " + (out / "bad-pose.json").string());
    EXPECT_EQ(r.status, 1);
    EXPECT_NE(r.output.find("bad-pose.json: /look_at"), std::string::npos) << r.output;
    // An all-zero frame (a covered lens) is read, and has no head.
    {
        std::ofstream f(out / "dark.raw", std::ios::binary);
        f << std::string(614400, '\0');
    }
    r = run_cave("depth-head --frame " + (out / "dark.raw").string() + " --json", false);
    EXPECT_EQ(r.status, 0);
    EXPECT_EQ(nlohmann::json::parse(r.output)["heads"].size(), 0u);
}

TEST(CliDepth, DepthSkeletonPrintsFifteenJointsAsJson) {
    // One fist raised high (image right: the person's left hand), the other arm hanging.
    const Result r = run_cave(
        "depth-skeleton --frame " + skeltrack("depth-data-1038901490") + " --size 640x480 --format u16mm --intrinsics 525,525,319.5,239.5 --json",
        false);
    ASSERT_EQ(r.status, 0) << r.output;
    const auto j = nlohmann::json::parse(r.output);
    ASSERT_EQ(j["skeletons"].size(), 1u);
    const auto& joints = j["skeletons"][0]["joints"];
    const std::set<std::string> names{"head",  "neck",     "left_shoulder", "right_shoulder", "left_elbow", "right_elbow", "left_hand", "right_hand",
                                      "torso", "left_hip", "right_hip",     "left_knee",      "right_knee", "left_foot",   "right_foot"};
    EXPECT_EQ(joints.size(), names.size());
    for (const std::string& n : names) {
        ASSERT_TRUE(joints.contains(n)) << n;
        EXPECT_EQ(joints[n]["pixel"].size(), 2u) << n;
        EXPECT_EQ(joints[n]["position"].size(), 3u) << n;
        EXPECT_GE(joints[n]["confidence"].get<double>(), 0.0) << n;
        EXPECT_LE(joints[n]["confidence"].get<double>(), 1.0) << n;
    }
    EXPECT_NEAR(joints["head"]["pixel"][0].get<double>(), 310, 30);
    EXPECT_NEAR(joints["left_hand"]["pixel"][0].get<double>(), 515, 30);
    EXPECT_NEAR(joints["left_hand"]["pixel"][1].get<double>(), 105, 30);
    EXPECT_NEAR(joints["right_hand"]["pixel"][1].get<double>(), 410, 30);
    EXPECT_NEAR(joints["head"]["position"][2].get<double>(), 1.3, 0.15);

    // No person: an empty list; a short frame: named, status 1.
    const auto out = cave::test::output_dir("cli_depth_skeleton");
    {
        std::ofstream f(out / "dark.raw", std::ios::binary);
        f << std::string(614400, '\0');
        std::ofstream g(out / "short.raw", std::ios::binary);
        g << std::string(1000, '\0');
    }
    const Result dark = run_cave("depth-skeleton --frame " + (out / "dark.raw").string() + " --json", false);
    EXPECT_EQ(dark.status, 0);
    EXPECT_EQ(nlohmann::json::parse(dark.output)["skeletons"].size(), 0u);
    const Result bad = run_cave("depth-skeleton --frame " + (out / "short.raw").string());
    EXPECT_EQ(bad.status, 1);
    EXPECT_NE(bad.output.find("short.raw"), std::string::npos) << bad.output;
    EXPECT_EQ(run_cave("depth-skeleton").status, 2);
    EXPECT_EQ(run_cave("depth-skeleton --frame x --intrinsics 1,2").status, 2);
}

// The camera's lens from pictures of a checkerboard: --simulate draws them through a known
// lens, the calibration gives it back; the lens file is what the depth tools read.
TEST(CliDepth, CalibrateIntrinsicsRecoversTheSimulatedLens) {
    const auto out = cave::test::output_dir("cli_calibrate_intrinsics");
    const std::string pictures = (out / "views").string(), lens_file = (out / "lens.json").string();
    const Result r = run_cave("calibrate-intrinsics --simulate " + pictures + " --board 7x5 --square 0.03 --json --out " + lens_file, false);
    ASSERT_EQ(r.status, 0) << r.output;
    const auto j = nlohmann::json::parse(r.output);
    const auto truth = nlohmann::json::parse(std::ifstream(out / "views" / "true-lens.json"));
    EXPECT_EQ(j["views_used"], 16);
    EXPECT_EQ(j["views"].size(), 16u);
    EXPECT_EQ(j["width"], 320);
    EXPECT_LT(j["rms_px"].get<double>(), 0.25);
    for (const char* k : {"fx", "fy"}) EXPECT_NEAR(j[k].get<double>(), truth[k].get<double>(), 0.01 * truth[k].get<double>()) << k;
    for (const char* k : {"cx", "cy"}) EXPECT_NEAR(j[k].get<double>(), truth[k].get<double>(), 2.0) << k;
    EXPECT_NEAR(j["distortion"][0].get<double>(), truth["distortion"][0].get<double>(), 0.03) << "k1";
    const auto written = nlohmann::json::parse(std::ifstream(lens_file));
    EXPECT_EQ(written["fx"], j["fx"]);
    EXPECT_FALSE(written.contains("views"));
    // Too few pictures of the board, a picture that is not there, a bad board: clear errors.
    Result e = run_cave("calibrate-intrinsics --board 7x5 " + pictures + "/view_00.png " + pictures + "/view_01.png");
    EXPECT_EQ(e.status, 1);
    EXPECT_NE(e.output.find("found in 2 of 2 images; at least 3 are needed"), std::string::npos) << e.output;
    e = run_cave("calibrate-intrinsics --board 7x5 " + pictures + "/view_00.png " + pictures + "/missing.png");
    EXPECT_EQ(e.status, 1);
    EXPECT_NE(e.output.find("missing.png"), std::string::npos) << e.output;
    e = run_cave("calibrate-intrinsics --board 6x6 " + pictures + "/view_00.png");
    EXPECT_EQ(e.status, 2);
    EXPECT_NE(e.output.find("must differ"), std::string::npos) << e.output;
    e = run_cave("calibrate-intrinsics --board seven " + pictures + "/view_00.png");
    EXPECT_EQ(e.status, 2);
    EXPECT_EQ(run_cave("calibrate-intrinsics").status, 2);
}

TEST(CliDepth, CalibrateDepthWritesATableAndAReport) {
    const auto out = cave::test::output_dir("cli_calibrate_depth");
    const std::string table = (out / "kinect.dlt").string(), csv = (out / "obs.csv").string();
    Result r = run_cave("calibrate-depth --simulate --poses 30 --out " + table + " --report " + (out / "report.json").string() + " --coverage " +
                        (out / "coverage").string() + " --save-observations " + csv);
    ASSERT_EQ(r.status, 0) << r.output;
    EXPECT_NE(r.output.find("30/30 board poses"), std::string::npos) << r.output;
    std::ifstream f(out / "report.json");
    const auto report = nlohmann::json::parse(f);
    EXPECT_GT(report["observations"].get<int>(), 1000);
    EXPECT_GT(report["held_out"]["systematic_mae_mm"]["before"].get<double>(), 50.0);
    EXPECT_LT(report["held_out"]["systematic_mae_mm"]["after"].get<double>(), report["held_out"]["systematic_mae_mm"]["before"].get<double>());
    EXPECT_TRUE(std::filesystem::exists(out / "coverage" / "coverage-050.png"));
    EXPECT_TRUE(std::filesystem::exists(out / "coverage" / "coverage-100.png"));

    // The recorded path reads what the simulated one saved, and makes the same table.
    r = run_cave("calibrate-depth --observations " + csv + " --out " + (out / "again.dlt").string());
    ASSERT_EQ(r.status, 0) << r.output;
    std::ifstream a(table, std::ios::binary), b(out / "again.dlt", std::ios::binary);
    EXPECT_TRUE(std::string(std::istreambuf_iterator<char>(a), {}) == std::string(std::istreambuf_iterator<char>(b), {})) << "the same table";

    {
        std::ofstream bad(out / "bad.csv");
        bad << "u,v,measured_mm,true_distance_m\n100,200,1500,1.5\n100,200,abc,1.5\n";
    }
    r = run_cave("calibrate-depth --observations " + (out / "bad.csv").string() + " --out " + (out / "x.dlt").string());
    EXPECT_EQ(r.status, 1);
    EXPECT_NE(r.output.find("bad.csv: line 3"), std::string::npos) << r.output;
    EXPECT_EQ(run_cave("calibrate-depth --out x.dlt").status, 2);
    EXPECT_EQ(run_cave("calibrate-depth --simulate").status, 2);

    // depth-sim uses the table; a damaged one is refused by name.
    r = run_cave("depth-sim --sequence arm_raise --correction " + table + " --json", false);
    ASSERT_EQ(r.status, 0) << r.output;
    const auto sim = nlohmann::json::parse(r.output)["sequences"][0];
    EXPECT_EQ(sim["name"], "arm_raise");
    EXPECT_EQ(sim["took_a_hand"], 0);
    EXPECT_GT(sim["detected"].get<int>(), 200);
    {
        std::ofstream bad(out / "bad.dlt");
        bad << "CAVEDLT1";
    }
    r = run_cave("depth-sim --sequence arm_raise --correction " + (out / "bad.dlt").string());
    EXPECT_EQ(r.status, 1);
    EXPECT_NE(r.output.find("bad.dlt: truncated header"), std::string::npos) << r.output;
    EXPECT_EQ(run_cave("depth-sim --sequence skiing").status, 2);
}

// The paper's procedure from a recording: the camera's frames and a 6-DOF tracker's board
// poses as two device streams (simulated: board.0 sweeps the board, kinect.0 renders it),
// paired where the board stood still; the table is tested on board poses it never saw.
TEST(CliDepth, CalibrateDepthFromARecordedSweep) {
    const auto out = cave::test::output_dir("cli_calibrate_depth_recording");
    const std::string session = (out / "sweep.mcap").string(), table = (out / "t.dlt").string(), report = (out / "report.json").string();
    ASSERT_EQ(run_cave("record --simulate --duration 4 --devices kinect.0,kinect.1,board.0 --compression zstd --out " + session).status, 0);
    Result r = run_cave("calibrate-depth --recording " + session + " --out " + table + " --report " + report);
    ASSERT_EQ(r.status, 0) << r.output;
    const auto j = nlohmann::json::parse(std::ifstream(report));
    EXPECT_EQ(j["recording"]["frames"], 121);
    EXPECT_GT(j["recording"]["frames_paired"].get<int>(), 60);
    EXPECT_GT(j["recording"]["frames_moving"].get<int>(), 10) << "frames taken as the board moved are left out";
    EXPECT_GT(j["held_out"]["corners"].get<int>(), 300);
    const double before = j["held_out"]["mae_mm"]["before"].get<double>(), after = j["held_out"]["mae_mm"]["after"].get<double>();
    EXPECT_GT(before, 50.0) << "the sensor's Table-1-shaped error";
    EXPECT_LT(after, before / 3.0);
    EXPECT_TRUE(std::filesystem::exists(table));
    // depth-sim reads the table it made.
    EXPECT_EQ(run_cave("depth-sim --sequence arm_raise --correction " + table).status, 0);
    // The same sweep calibrates the second camera (the paper: several cameras at once).
    r = run_cave("calibrate-depth --recording " + session + " --camera kinect.1 --out " + (out / "t1.dlt").string() + " --report " + report);
    ASSERT_EQ(r.status, 0) << r.output;
    const auto second = nlohmann::json::parse(std::ifstream(report));
    EXPECT_GT(second["held_out"]["corners"].get<int>(), 100);
    EXPECT_LT(second["held_out"]["mae_mm"]["after"].get<double>(), second["held_out"]["mae_mm"]["before"].get<double>());

    // Without the tracker's stream, or with options of the other modes: clear errors.
    const std::string no_board = (out / "no-board.mcap").string();
    ASSERT_EQ(run_cave("record --simulate --duration 1 --devices kinect.0 --out " + no_board).status, 0);
    r = run_cave("calibrate-depth --recording " + no_board + " --out " + table);
    EXPECT_EQ(r.status, 1);
    EXPECT_NE(r.output.find("no board.0/pose stream"), std::string::npos) << r.output;
    r = run_cave("calibrate-depth --recording " + (out / "missing.mcap").string() + " --out " + table);
    EXPECT_EQ(r.status, 1);
    EXPECT_NE(r.output.find("missing.mcap"), std::string::npos) << r.output;
    EXPECT_EQ(run_cave("calibrate-depth --recording " + session + " --camera kinect.7 --out " + table).status, 2);
    EXPECT_EQ(run_cave("calibrate-depth --recording " + session + " --intrinsics 1,2,3,4 --out " + table).status, 2);
    EXPECT_EQ(run_cave("calibrate-depth --simulate --board 9x7 --out " + table).status, 2);
    EXPECT_EQ(run_cave("calibrate-depth --simulate --recording " + session + " --out " + table).status, 2);
}

// A live DTrack tracker (dtrack.0) recorded by cave record: the datagrams a DTrack
// controller would send, over UDP on this machine, become the recording's dtrack.0/pose.
TEST(CliDepth, RecordsALiveDTrackTracker) {
    const auto out = cave::test::output_dir("cli_record_dtrack");
    std::filesystem::create_directories(out / "content" / "devices");
    const int port = 40000 + ::getpid() % 20000 + 1;
    std::ofstream(out / "content" / "devices" / "dtrack.json") << R"({"port": )" << port << R"(, "body": 1})";
    const std::string file = (out / "tracker.mcap").string();
    FILE* recorder = popen(
        (std::string(CAVE_BINARY) + " record --devices dtrack.0 --duration 3 --content " + (out / "content").string() + " --out " + file + " 2>&1")
            .c_str(),
        "r");
    ASSERT_NE(recorder, nullptr);
    const int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
    sockaddr_in to{};
    to.sin_family = AF_INET;
    to.sin_port = htons(static_cast<std::uint16_t>(port));
    to.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    // 60 Hz for 2.5 s: the board 1.2 m up (DTrack's z), then moved.
    for (int k = 0; k < 150; ++k) {
        const std::string datagram =
            "fr " + std::to_string(k) + "\n6d 1 [1 1.000][" + std::to_string(k < 75 ? 0 : 100) + " -500 1200][1 0 0 0 1 0 0 0 1]\n";
        ::sendto(fd, datagram.data(), datagram.size(), 0, reinterpret_cast<const sockaddr*>(&to), sizeof to);
        std::this_thread::sleep_for(std::chrono::milliseconds(16));
    }
    ::close(fd);
    std::string log;
    char buf[256];
    while (std::fgets(buf, sizeof buf, recorder)) log += buf;
    ASSERT_EQ(pclose(recorder), 0) << log;
    const Result info = run_cave("replay-info " + file + " --json", false);
    ASSERT_EQ(info.status, 0) << info.output;
    const auto j = nlohmann::json::parse(info.output);
    bool found = false;
    for (const auto& c : j["streams"])
        if (c["channel"] == "dtrack.0/pose") {
            found = true;
            EXPECT_GT(c["messages"].get<int>(), 60) << log;  // the first datagrams may come before the socket is open
        }
    EXPECT_TRUE(found) << info.output;
}

// `cave devices`: the device catalog as an installer sees it. On this machine every device
// is absent, each with its driver's own reason; a DTrack sender on the wire makes dtrack.0
// present.
TEST(CliDevices, EveryDeviceWithWhyItIsAbsent) {
    const Result r = run_cave("devices --json", false, "env -u DISPLAY ");
    ASSERT_EQ(r.status, 0) << r.output;
    const auto j = nlohmann::json::parse(r.output);
    std::set<std::string> ids;
    for (const auto& d : j["devices"]) {
        for (const char* key : {"id", "kind", "driver", "config", "present", "reason"}) EXPECT_TRUE(d.contains(key)) << key << ": " << d.dump();
        EXPECT_TRUE(ids.insert(d["id"].get<std::string>()).second) << "listed twice: " << d["id"];
        EXPECT_FALSE(d["present"].get<bool>()) << d.dump();
        ASSERT_TRUE(d["reason"].is_string()) << d.dump();
        EXPECT_FALSE(d["reason"].get<std::string>().empty()) << d.dump();
        if (!d["config"].is_null()) {
            EXPECT_TRUE(std::filesystem::exists(d["config"].get<std::string>())) << d.dump();
        }
    }
    for (const char* id : {"keyboard", "mouse", "gamepad.0", "wiimote.0", "gpio.extinguisher", "kinect.0", "kinect.1", "dtrack.0", "natnet.0",
                           "vrpn.0", "head.0", "board.0"})
        EXPECT_EQ(ids.count(id), 1u) << id;
    const auto reason = [&](const std::string& id) {
        for (const auto& d : j["devices"])
            if (d["id"] == id) return d["reason"].get<std::string>();
        return std::string();
    };
    EXPECT_NE(reason("wiimote.0").find("0x057e"), std::string::npos) << reason("wiimote.0");
    EXPECT_NE(reason("gpio.extinguisher").find("gpiochip0"), std::string::npos) << reason("gpio.extinguisher");
    EXPECT_NE(reason("kinect.0").find("/dev/video0"), std::string::npos) << reason("kinect.0");
    EXPECT_NE(reason("keyboard").find("display"), std::string::npos) << reason("keyboard");
    EXPECT_NE(reason("head.0").find("simulated"), std::string::npos) << reason("head.0");
    EXPECT_NE(reason("vrpn.0").find("VRPN server Tracker0@localhost:3883"), std::string::npos) << reason("vrpn.0");
    EXPECT_NE(reason("natnet.0").find("no tracker output"), std::string::npos) << reason("natnet.0");
    const Result text = run_cave("devices", true, "env -u DISPLAY ");
    EXPECT_EQ(text.status, 0) << text.output;
    EXPECT_NE(text.output.find("dtrack.0"), std::string::npos) << text.output;
}

TEST(CliDevices, ATrackerThatSendsIsPresent) {
    const auto out = cave::test::output_dir("cli_devices_dtrack");
    std::filesystem::create_directories(out / "content" / "devices");
    const int port = 40000 + ::getpid() % 20000 + 2;
    std::ofstream(out / "content" / "devices" / "dtrack.json") << R"({"port": )" << port << R"(, "body": 1})";
    std::atomic<bool> done{false};
    std::thread sender([&] {
        const int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
        sockaddr_in to{};
        to.sin_family = AF_INET;
        to.sin_port = htons(static_cast<std::uint16_t>(port));
        to.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
        for (int k = 0; !done; ++k) {
            const std::string datagram = "fr " + std::to_string(k) + "\n6d 1 [1 1.000][0 -500 1200][1 0 0 0 1 0 0 0 1]\n";
            ::sendto(fd, datagram.data(), datagram.size(), 0, reinterpret_cast<const sockaddr*>(&to), sizeof to);
            std::this_thread::sleep_for(std::chrono::milliseconds(16));
        }
        ::close(fd);
    });
    const Result r = run_cave("devices --json --content " + (out / "content").string(), false, "env -u DISPLAY ");
    done = true;
    sender.join();
    ASSERT_EQ(r.status, 0) << r.output;
    const auto j = nlohmann::json::parse(r.output);
    for (const auto& d : j["devices"]) {
        if (d["id"] != "dtrack.0") continue;
        EXPECT_TRUE(d["present"].get<bool>()) << d.dump();
        EXPECT_TRUE(d["reason"].is_null()) << d.dump();
    }
}

TEST(CliDepth, RunFollowsTheHeadTheKinectSees) {
    const auto out = cave::test::output_dir("cli_run_kinect");
    const std::string file = (out / "session.mcap").string();
    ASSERT_EQ(run_cave("record --simulate --duration 4 --devices kinect.0,wiimote.0 --out " + file).status, 0);
    auto run = [&](const std::string& extra) {
        const Result r = run_cave("run --replay " + file + " --no-render --json " + extra, false);
        EXPECT_EQ(r.status, 0) << r.output;
        return nlohmann::json::parse(r.output);
    };
    const auto one = run("--head-source kinect --threads 1");
    const auto two = run("--head-source kinect --threads 2");
    EXPECT_EQ(one["actions"]["head_channel"], "kinect.0.head");
    EXPECT_TRUE(one["actions"]["head_tracked"].get<bool>());
    EXPECT_EQ(one["state_hash"], two["state_hash"]) << "the tracker on replayed frames is deterministic";
    // The trainee walks about the middle of the CAVE at head height.
    const auto p = one["actions"]["head_position"];
    EXPECT_NEAR(p[1].get<double>(), 1.6, 0.15);
    EXPECT_LT(std::abs(p[0].get<double>()), 0.8);
    EXPECT_LT(std::abs(p[2].get<double>()), 1.2);

    // A second camera (kinect.1, content/devices/kinect-1.json): both trackers run on the
    // replayed frames and their heads are fused; still deterministic.
    const std::string both = (out / "two-cameras.mcap").string();
    ASSERT_EQ(run_cave("record --simulate --duration 3 --devices kinect.0,kinect.1,wiimote.0 --out " + both).status, 0);
    auto run_both = [&](const std::string& threads) {
        const Result r = run_cave("run --replay " + both + " --no-render --json --head-source kinect --threads " + threads, false);
        EXPECT_EQ(r.status, 0) << r.output;
        return nlohmann::json::parse(r.output);
    };
    const auto fused = run_both("1");
    EXPECT_EQ(fused["actions"]["head_channel"], "kinect.0.head");
    EXPECT_EQ(fused["actions"]["head_fused_with"], nlohmann::json::array({"kinect.1.head"}));
    EXPECT_TRUE(fused["actions"]["head_tracked"].get<bool>());
    EXPECT_EQ(fused["state_hash"], run_both("2")["state_hash"]);
    const auto q = fused["actions"]["head_position"];
    EXPECT_NEAR(q[1].get<double>(), 1.6, 0.15);
    EXPECT_LT(std::abs(q[0].get<double>()), 0.8);
    EXPECT_LT(std::abs(q[2].get<double>()), 1.2);
    // kinect.1 without its config is refused by name (a second camera has no default pose).
    const auto bare = out / "bare-content";
    std::filesystem::create_directories(bare / "devices");
    const Result no_config = run_cave("run --replay " + both + " --no-render --head-source kinect --content " + bare.string());
    EXPECT_EQ(no_config.status, 1);
    EXPECT_NE(no_config.output.find("kinect-1.json"), std::string::npos) << no_config.output;

    const auto fixed = run("--head-source fixed");
    EXPECT_FALSE(fixed["actions"]["head_tracked"].get<bool>());
    EXPECT_EQ(run_cave("run --replay " + file + " --head-source sonar --no-render").status, 2);
    EXPECT_EQ(run_cave("run --head-source kinect --no-render").status, 2);
    // A recording without a depth camera cannot give a Kinect head.
    const std::string no_depth = (out / "remote.mcap").string();
    ASSERT_EQ(run_cave("record --simulate --duration 1 --devices wiimote.0 --out " + no_depth).status, 0);
    const Result r = run_cave("run --replay " + no_depth + " --head-source kinect --no-render");
    EXPECT_EQ(r.status, 2);
    EXPECT_NE(r.output.find("no kinect.0/depth"), std::string::npos) << r.output;
}

TEST(CliDepth, UsbPlanWarnsAboutAnOverCommittedBus) {
    const std::string data = std::string(CAVE_SOURCE_DIR) + "/tests/data/usb/";
    Result r = run_cave("usb-plan --from " + data + "cave-pc-overcommitted.json");
    EXPECT_EQ(r.status, 3) << r.output;
    EXPECT_NE(r.output.find("warning: bus 1 (480 Mbit/s) is over its periodic budget"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("suggestion: move Xbox NUI Camera"), std::string::npos) << r.output;
    const auto out = cave::test::output_dir("cli_usb_plan");
    r = run_cave("usb-plan --from " + data + "cave-pc-fits.json --json --save " + (out / "saved.json").string(), false);
    EXPECT_EQ(r.status, 0) << r.output;
    const auto j = nlohmann::json::parse(r.output);
    EXPECT_EQ(j["buses"].size(), 2u);
    EXPECT_NEAR(j["buses"][0]["claimed_mbps"].get<double>(), 245.76, 0.01);
    EXPECT_TRUE(j["warnings"].empty());
    // What --save wrote plans the same.
    const Result again = run_cave("usb-plan --from " + (out / "saved.json").string() + " --json", false);
    EXPECT_EQ(nlohmann::json::parse(again.output)["buses"], j["buses"]);
    {
        std::ofstream bad(out / "bad.json");
        bad << R"({"devices": [{"bus": 1}]})";
    }
    r = run_cave("usb-plan --from " + (out / "bad.json").string());
    EXPECT_EQ(r.status, 1);
    EXPECT_NE(r.output.find("bad.json: /devices/0"), std::string::npos) << r.output;
    // This machine's own buses (none in a container): it runs and says so.
    EXPECT_NE(run_cave("usb-plan").status, 2);
    EXPECT_EQ(run_cave("kinect-motor --led purple").status, 2);
    r = run_cave("kinect-motor --state");
    if (r.status != 0) {
        EXPECT_NE(r.output.find("045e:02b0"), std::string::npos) << r.output;
    }
}
