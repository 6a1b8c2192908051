// The render cluster end to end (docs/cluster.md): mpirun on this one machine, one process
// per rank, headless on lavapipe. The walls a cluster writes must be the walls one process
// draws, bit for bit, with the same final state hash -- and stay so across a killed rank.
#include <gtest/gtest.h>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <cmath>

#include <chrono>
#include <fstream>
#include <thread>

#include "cave/core/config.hpp"
#include "cave_cli.hpp"
#include "xorg_dummy.hpp"
#include "xvfb.hpp"

namespace cave {
namespace {

namespace fs = std::filesystem;

fs::path out_dir(const std::string& name) {
    const auto d = fs::path(CAVE_TEST_OUTPUT_DIR) / name;
    fs::remove_all(d);
    return d;
}

std::string mpirun(unsigned ranks) {
    return std::string("mpirun ") + (geteuid() == 0 ? "--allow-run-as-root " : "") + "--oversubscribe -np " + std::to_string(ranks) + " ";
}

test::CliResult run_command(const std::string& command) {
    FILE* pipe = popen((command + " 2>&1").c_str(), "r");
    if (!pipe) return {-1, "popen failed"};
    std::string out;
    char buf[4096];
    while (std::fgets(buf, sizeof buf, pipe)) out += buf;
    const int status = pclose(pipe);
    return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

test::CliResult run_cluster(unsigned ranks, const std::string& args) { return run_command(mpirun(ranks) + CAVE_BINARY + " run --cluster " + args); }

std::string state_hash(const std::string& output) {
    const auto at = output.rfind("state-hash: ");
    return at == std::string::npos ? std::string() : output.substr(at + 12, 16);
}

std::string file_bytes(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// Every wall image of `one` (a single process's --wall-images) is in `cluster`, byte for
// byte (stb's PNG encoder is deterministic: equal bytes are equal pixels). Returns how many.
std::size_t expect_same_walls(const fs::path& one, const fs::path& cluster, const std::vector<std::string>& screens) {
    std::size_t compared = 0;
    for (const std::string& s : screens) {
        const fs::path dir = one / ("wall-" + s);
        EXPECT_TRUE(fs::is_directory(dir)) << dir;
        std::size_t here = 0;
        for (const auto& e : fs::directory_iterator(dir)) {
            const fs::path other = cluster / ("wall-" + s) / e.path().filename();
            EXPECT_TRUE(fs::exists(other)) << other;
            EXPECT_TRUE(file_bytes(e.path()) == file_bytes(other)) << "wall " << s << " " << e.path().filename() << " differs";
            ++here;
        }
        std::size_t there = 0;
        for ([[maybe_unused]] const auto& e : fs::directory_iterator(cluster / ("wall-" + s))) ++there;
        EXPECT_EQ(here, there) << s;
        compared += here;
    }
    return compared;
}

const std::string recording = std::string(CAVE_RECORDINGS_DIR) + "/residential-pass.mcap";

TEST(Cluster, TheKasselCaveOnFourRanksDrawsTheWallsOfOneProcess) {
    const auto one = out_dir("cluster-kassel-one"), job = out_dir("cluster-kassel-job");
    const std::string session = "--replay " + recording + " --seconds 4 --every 10 --size 768x192 ";
    const auto single = test::run_cave("run " + session + "--wall-images --out " + one.string());
    ASSERT_EQ(single.status, 0) << single.output;
    const auto cluster = run_cluster(4, session + "--out " + job.string());
    ASSERT_EQ(cluster.status, 0) << cluster.output;
    ASSERT_FALSE(state_hash(single.output).empty()) << single.output;
    EXPECT_EQ(state_hash(cluster.output), state_hash(single.output));
    EXPECT_EQ(expect_same_walls(one, job, {"left", "centre", "right"}), 3u * 12u);

    const Json summary = load_json_file(job / "summary.json").root;
    const Json& c = summary["cluster"];
    EXPECT_EQ(c["ranks"], 4);
    EXPECT_EQ(c["screens"], Json({{"left", 1}, {"centre", 2}, {"right", 3}}));
    EXPECT_EQ(c["frames"], 12);
    EXPECT_EQ(c["images_per_rank"], Json({0, 12, 12, 12}));
    EXPECT_GT(c["packet_bytes"]["max"].get<double>(), 0);
    EXPECT_LE(c["packet_bytes"]["max"].get<double>(), c["body_bytes"]["max"].get<double>());
    EXPECT_EQ(summary["images"], 36);
    EXPECT_EQ(load_json_file(job / "cluster-progress.json").root["frame"], 11);
    // The master keeps the session's report; it matches the single process's, and its key
    // frames come from the walls' own images.
    EXPECT_EQ(load_json_file(job / "report.json").root["state_hash"], load_json_file(one / "report.json").root["state_hash"]);
    EXPECT_TRUE(fs::exists(job / "keyframes" / "end-centre.png"));
    EXPECT_NE(file_bytes(job / "report.html").find("data:image/png;base64,"), std::string::npos);
}

TEST(Cluster, FiveScreensOnThreeRanksWithTheMasterDrawingThePinnedFloor) {
    const auto one = out_dir("cluster-five-one"), job = out_dir("cluster-five-job");
    fs::create_directories(job);
    // The bundled five-sided CAVE with its floor pinned to the master ("node": 0).
    Json display = load_json_file(fs::path(CAVE_CONTENT_DIR) / "displays" / "five-sided-cave.json").root;
    display["screens"][4]["node"] = 0;
    const fs::path file = job.parent_path() / "cluster-five-display.json";
    std::ofstream(file) << display.dump(2);
    const std::string session = "--replay " + recording + " --display " + file.string() + " --seconds 3 --every 15 --size 960x192 ";
    const auto single = test::run_cave("run " + session + "--wall-images --out " + one.string());
    ASSERT_EQ(single.status, 0) << single.output;
    const auto cluster = run_cluster(3, session + "--out " + job.string());
    ASSERT_EQ(cluster.status, 0) << cluster.output;
    EXPECT_EQ(state_hash(cluster.output), state_hash(single.output));
    EXPECT_EQ(expect_same_walls(one, job, {"front", "left", "right", "back", "floor"}), 5u * 6u);
    const Json summary = load_json_file(job / "summary.json").root;
    const Json& c = summary["cluster"];
    EXPECT_EQ(c["screens"], Json({{"front", 1}, {"left", 2}, {"right", 1}, {"back", 2}, {"floor", 0}}));
    EXPECT_EQ(c["images_per_rank"], Json({6, 12, 12}));
}

std::optional<std::uint64_t> progress(const fs::path& dir) {
    try {
        return load_json_file(dir / "cluster-progress.json").root["frame"].get<std::uint64_t>();
    } catch (const std::exception&) {
        return std::nullopt;
    }
}
pid_t pid_of_rank(const fs::path& dir, int rank) {
    std::ifstream in(dir / ("cluster-rank-" + std::to_string(rank) + ".pid"));
    pid_t pid = 0;
    in >> pid;
    return pid;
}

struct KilledRank {
    pid_t victim = 0;  // none: the job never got there (or the rank had ended)
    std::uint64_t after = 0;  // the progress frame when it was killed
};

// Kills rank 1 -- a wall's process, with SIGKILL: no goodbye -- once `frames` frames are on
// the walls (gives up after two minutes).
KilledRank kill_rank_1_after(const fs::path& job, std::uint64_t frames) {
    using clock = std::chrono::steady_clock;
    const auto give_up = clock::now() + std::chrono::seconds(120);
    while (clock::now() < give_up) {
        if (auto f = progress(job); f && *f >= frames) {
            if (const pid_t victim = pid_of_rank(job, 1); victim > 0) return kill(victim, SIGKILL) == 0 ? KilledRank{victim, *f} : KilledRank{};
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return {};
}

TEST(Cluster, AKilledRenderRankIsRestartedAndTheSessionResumesAtItsFrame) {
    const auto one = out_dir("cluster-kill-one"), job = out_dir("cluster-kill-job");
    const std::string session = "--replay " + recording + " --seconds 12 --every 5 --size 768x192 ";
    const auto single = test::run_cave("run " + session + "--wall-images --out " + one.string());
    ASSERT_EQ(single.status, 0) << single.output;

    test::CliResult launched;
    std::thread launcher([&] { launched = test::run_cave("cluster --oversubscribe --np 4 -- run " + session + "--out " + job.string()); });
    const KilledRank killed = kill_rank_1_after(job, 10);
    if (killed.victim <= 0) launcher.join();
    ASSERT_GT(killed.victim, 0) << "the job never showed ten frames, or rank 1 had already ended";
    const pid_t victim = killed.victim;
    const std::uint64_t killed_after = killed.after;
    using clock = std::chrono::steady_clock;
    const auto give_up = clock::now() + std::chrono::seconds(120);
    const auto killed_at = clock::now();
    // The restarted job's rank 1 is a new process; its first new frame on the walls is the resume.
    double resumed_s = -1;
    while (clock::now() < give_up && resumed_s < 0) {
        const pid_t now = pid_of_rank(job, 1);
        if (now > 0 && now != victim) {
            if (auto f = progress(job); f && *f > killed_after + 1) resumed_s = std::chrono::duration<double>(clock::now() - killed_at).count();
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    launcher.join();
    ASSERT_EQ(launched.status, 0) << launched.output;
    EXPECT_NE(launched.output.find("restarting it at frame"), std::string::npos) << launched.output;
    EXPECT_NE(launched.output.find("1 restart(s)"), std::string::npos) << launched.output;
    std::printf("killed rank 1 after frame %llu; the walls went on %.2f s later\n", static_cast<unsigned long long>(killed_after), resumed_s);
    EXPECT_EQ(state_hash(launched.output), state_hash(single.output));
    EXPECT_EQ(expect_same_walls(one, job, {"left", "centre", "right"}), 3u * 72u);
    const Json summary = load_json_file(job / "summary.json").root;
    EXPECT_GE(summary["cluster"]["resume_frame"].get<std::uint64_t>(), killed_after);
}

// --realtime keeps the walls at the session's pace, but a restarted job's fast-forward
// never waits: resumed 2 s into a 3 s session, the frame loop takes about 1 s, not 3.
TEST(Cluster, ARealTimeJobResumesWithoutReplayingInRealTime) {
    const auto job = out_dir("cluster-realtime");
    const auto r =
        run_cluster(2, "--replay " + recording + " --seconds 3 --every 5 --size 384x96 --realtime --resume-frame 12 --out " + job.string());
    ASSERT_EQ(r.status, 0) << r.output;
    const Json summary = load_json_file(job / "summary.json").root;
    EXPECT_EQ(summary["cluster"]["frames"], 6);  // 12..17
    EXPECT_GE(summary["wall_seconds"].get<double>(), 0.9);
    EXPECT_LT(summary["wall_seconds"].get<double>(), 2.5);
    EXPECT_FALSE(fs::exists(job / "wall-left" / "frame_00011.png"));
    EXPECT_TRUE(fs::exists(job / "wall-left" / "frame_00012.png"));
}

// Each wall rank shows its screens in a window of its own (a projector), frame-locked.
TEST(Cluster, WallWindowsUnderXvfbShowEveryFrame) {
    test::Xvfb x;
    const auto job = out_dir("cluster-windows");
    const auto r = run_command(mpirun(4) + "-x DISPLAY " + CAVE_BINARY + " run --cluster --wall-windows --no-vsync --replay " + recording +
                               " --seconds 2 --every 10 --size 768x192 --out " + job.string());
    ASSERT_EQ(r.status, 0) << r.output;
    const Json summary = load_json_file(job / "summary.json").root;
    EXPECT_EQ(summary["cluster"]["frames"], 6);
    EXPECT_EQ(summary["cluster"]["images_per_rank"], Json({0, 6, 6, 6}));  // presented in the windows
    EXPECT_FALSE(fs::exists(job / "wall-left"));
    // lavapipe has no hardware swap barrier: each wall says so once, and keeps the MPI one.
    EXPECT_NE(r.output.find("no hardware swap barrier (llvmpipe"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("does not offer VK_NV_present_barrier); the MPI swap barrier alone keeps the walls in step"), std::string::npos)
        << r.output;
    const auto alone = run_command(mpirun(1) + "-x DISPLAY " + CAVE_BINARY + " run --cluster --wall-windows --replay " + recording +
                                   " --seconds 1 --out " + job.string());
    EXPECT_EQ(alone.status, 2) << alone.output;
    EXPECT_NE(alone.output.find("--wall-windows: the master shows no window"), std::string::npos) << alone.output;
}

// A CAVE's walls on their projectors: each rank's wall window goes full screen on the
// monitor its screen names ("monitor" in the display), under Xorg with three dummy outputs.
TEST(Cluster, WallWindowsGoFullScreenOnTheMonitorsTheirScreensName) {
    const auto job = out_dir("cluster-monitors");
    test::XorgDummy x(3, "1024x768", job / "xorg");
    if (!x.available()) GTEST_SKIP() << x.why_not();
    Json display = load_json_file(std::string(CAVE_CONTENT_DIR) + "/displays/kassel-cave.json").root;
    const char* outputs[] = {"DUMMY2", "DUMMY1", "DUMMY0"};  // the left wall on the right-hand monitor: the names decide
    for (std::size_t i = 0; i < 3; ++i) display["screens"][i]["monitor"] = outputs[i];
    std::ofstream(job / "display.json") << display.dump(1);
    std::string geometry;
    std::thread look([&] {
        // While the walls show: where each window is (title: the rank's walls).
        for (int attempt = 0; attempt < 150 && geometry.find("right") == std::string::npos; ++attempt) {
            std::this_thread::sleep_for(std::chrono::milliseconds(100));
            geometry.clear();
            if (FILE* p = popen("for w in $(xdotool search --name '^cave' 2>/dev/null); do xwininfo -id $w | "
                                "awk '/xwininfo:/{t=$NF} /Absolute upper-left X/{x=$NF} /Width/{w=$NF} /Height/{print t, x, w, $NF}'; done",
                                "r")) {
                char line[256];
                while (std::fgets(line, sizeof line, p)) geometry += line;
                pclose(p);
            }
            if (std::count(geometry.begin(), geometry.end(), '\n') < 3) geometry.clear();
        }
    });
    const auto r = run_command(mpirun(4) + "-x DISPLAY " + CAVE_BINARY + " run --cluster --wall-windows --no-vsync --realtime --replay " + recording +
                               " --display " + (job / "display.json").string() + " --seconds 6 --every 10 --out " + job.string());
    look.join();
    ASSERT_EQ(r.status, 0) << r.output;
    // Each window covers its monitor: left at x 2048, centre at 1024, right at 0.
    EXPECT_NE(geometry.find("left\" 2048 1024 768"), std::string::npos) << geometry;
    EXPECT_NE(geometry.find("centre\" 1024 1024 768"), std::string::npos) << geometry;
    EXPECT_NE(geometry.find("right\" 0 1024 768"), std::string::npos) << geometry;
}

// A live session: the master has the hardware drivers (absent here: their state says why)
// and runs at the trainee's pace; the walls draw as ever.
TEST(Cluster, ALiveMasterRunsItsDriversInRealTime) {
    const auto job = out_dir("cluster-live");
    auto r = run_cluster(2, "--scenario residential --devices gpio.extinguisher --seconds 1.5 --every 10 --size 384x96 --out " + job.string());
    ASSERT_EQ(r.status, 0) << r.output;
    const Json summary = load_json_file(job / "summary.json").root;
    ASSERT_EQ(summary["devices"].size(), 1u);
    EXPECT_EQ(summary["devices"][0]["id"], "gpio.extinguisher");
    EXPECT_EQ(summary["devices"][0]["state"], "absent");
    EXPECT_GE(summary["wall_seconds"].get<double>(), 1.3);
    EXPECT_EQ(summary["cluster"]["images_per_rank"], Json({0, 15}));
    r = run_cluster(2, "--scenario residential --devices gpio.extinguisher --resume-frame 3 --out " + job.string());
    EXPECT_EQ(r.status, 2) << r.output;
    EXPECT_NE(r.output.find("a live session resumes from its own recording: --resume-from FILE"), std::string::npos) << r.output;
}

// The bundled content, with dtrack.json listening on `port` (a test's own, so parallel
// tests and a real tracker on 5000 do not meet).
fs::path content_with_dtrack_port(const fs::path& dir, int port) {
    fs::create_directories(dir / "devices");
    for (const auto& e : fs::directory_iterator(CAVE_CONTENT_DIR))
        if (e.path().filename() != "devices") fs::create_directory_symlink(e.path(), dir / e.path().filename());
    for (const auto& e : fs::directory_iterator(fs::path(CAVE_CONTENT_DIR) / "devices"))
        if (e.path().filename() != "dtrack.json") fs::create_symlink(e.path(), dir / "devices" / e.path().filename());
    std::ofstream(dir / "devices" / "dtrack.json") << R"({"port": )" << port << R"(, "body": 1, "up": "z"})";
    return dir;
}

// What an ART controller sends for the trainee's tracked glasses: 60 Hz datagrams, the head
// walking left and right at 1.7 m (DTrack's z up, millimetres), until told to stop.
class GlassesSender {
public:
    explicit GlassesSender(int port) : fd_(::socket(AF_INET, SOCK_DGRAM, 0)) {
        sockaddr_in to{};
        to.sin_family = AF_INET;
        to.sin_port = htons(static_cast<std::uint16_t>(port));
        to.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
        thread_ = std::thread([this, to] {
            for (int k = 0; !stop_; ++k) {
                const int x = static_cast<int>(600.0 * std::sin(k * 0.02));
                const std::string datagram = "fr " + std::to_string(k) + "\n6d 1 [1 1.000][" + std::to_string(x) + " 0 1700][1 0 0 0 1 0 0 0 1]\n";
                ::sendto(fd_, datagram.data(), datagram.size(), 0, reinterpret_cast<const sockaddr*>(&to), sizeof to);
                std::this_thread::sleep_for(std::chrono::microseconds(16667));
            }
        });
    }
    ~GlassesSender() {
        stop_ = true;
        thread_.join();
        ::close(fd_);
    }

private:
    int fd_;
    std::atomic<bool> stop_{false};
    std::thread thread_;
};

// A live session -- the head from a DTrack tracker over UDP -- survives a killed wall: the
// launcher keeps the recording as it was (session.part1.mcap), the master replays it step
// for step (every step's input digest as recorded), and the live tracker takes over. The
// resumed session's own recording is the whole session: its replay ends in the same state.
TEST(Cluster, AKilledRankOfALiveSessionResumesFromItsRecording) {
    const auto job = out_dir("cluster-live-kill");
    const int port = 40000 + ::getpid() % 20000 + 2;
    const fs::path content = content_with_dtrack_port(job / "content", port);
    GlassesSender glasses(port);
    const std::string session =
        // 12 s: under a loaded machine a live session presents fewer frames (it keeps to the
        // clock), and 6 s sometimes ended before the walls had shown the eight to kill after.
        "--scenario residential --devices dtrack.0 --head-source dtrack --seconds 12 --every 5 --size 768x192 --content " + content.string() + " ";
    test::CliResult launched;
    std::thread launcher([&] { launched = test::run_cave("cluster --oversubscribe --np 4 -- run " + session + "--out " + job.string()); });
    const KilledRank killed = kill_rank_1_after(job, 8);
    launcher.join();
    ASSERT_GT(killed.victim, 0) << "the job never showed eight frames, or rank 1 had already ended";
    const std::uint64_t killed_after = killed.after;
    ASSERT_EQ(launched.status, 0) << launched.output;
    EXPECT_NE(launched.output.find("recording the live session to"), std::string::npos) << launched.output;
    EXPECT_NE(launched.output.find("its live input replayed from"), std::string::npos) << launched.output;
    EXPECT_TRUE(fs::exists(job / "session.part1.mcap")) << "the recording as it was when the job died is kept";

    const Json summary = load_json_file(job / "summary.json").root;
    ASSERT_TRUE(summary.contains("resume")) << summary.dump(2);
    EXPECT_EQ(summary["resume"]["steps_mismatched"], 0) << "the replayed part is the session that died, step for step";
    EXPECT_GT(summary["resume"]["steps_checked"].get<int>(), 100);
    const auto resumed_at = summary["cluster"]["resume_frame"].get<std::uint64_t>();
    std::printf("killed rank 1 after frame %llu; resumed at frame %llu, the recording replayed to %.2f s\n",
                static_cast<unsigned long long>(killed_after), static_cast<unsigned long long>(resumed_at),
                summary["resume"]["input_until_s"].get<double>());
    EXPECT_GT(resumed_at, 0u);
    EXPECT_LE(resumed_at, killed_after + 1);
    EXPECT_GE(resumed_at + 4, killed_after) << "at most the last chunk (0.25 s) and a frame are not on record";
    EXPECT_TRUE(summary["actions"]["head_tracked"].get<bool>()) << "the tracker drove the head";

    // The whole session, replayed in one process, ends as the resumed one did.
    const auto replay = test::run_cave("run --replay " + (job / "session.mcap").string() + " --every 5 --size 768x192 --content " + content.string() +
                                       " --out " + (job / "replayed").string());
    ASSERT_EQ(replay.status, 0) << replay.output;
    EXPECT_EQ(state_hash(replay.output), state_hash(launched.output)) << replay.output;
    const Json replayed = load_json_file(job / "replayed" / "summary.json").root;
    EXPECT_EQ(replayed["replay"]["step_log"]["steps_mismatched"], 0);
    EXPECT_EQ(replayed["actions"]["head_channel"], "dtrack.0.pose") << "the replay follows the recorded head source";
}

TEST(Cluster, BadSetUpsAreClearErrorsThatEndTheWholeJob) {
    const auto out = out_dir("cluster-errors");
    auto r = run_cluster(2, "--no-render --out " + out.string());
    EXPECT_EQ(r.status, 2) << r.output;
    EXPECT_NE(r.output.find("--cluster draws a display rig's screens"), std::string::npos) << r.output;

    Json display = load_json_file(fs::path(CAVE_CONTENT_DIR) / "displays" / "kassel-cave.json").root;
    display["screens"][1]["node"] = 7;
    fs::create_directories(out);
    const fs::path file = out / "seven.json";
    std::ofstream(file) << display.dump(2);
    r = run_cluster(4, "--replay " + recording + " --display " + file.string() + " --seconds 1 --out " + out.string());
    EXPECT_EQ(r.status, 1) << r.output;
    EXPECT_NE(r.output.find(file.string() + ": /screens/1/node: screen \"centre\" is on node 7, but the job has ranks 0..3"), std::string::npos)
        << r.output;

    // Through the launcher: the session's own error is not worth a restart.
    r = test::run_cave("cluster --oversubscribe --np 4 -- run --replay " + recording + " --display " + file.string() + " --seconds 1 --out " +
                       out.string());
    EXPECT_EQ(r.status, 1) << r.output;
    EXPECT_NE(r.output.find("not restarting it"), std::string::npos) << r.output;
    EXPECT_EQ(r.output.find("restarting it at frame"), std::string::npos) << r.output;

    r = test::run_cave("cluster --np 2 run --scenario residential");
    EXPECT_EQ(r.status, 2) << r.output;
    EXPECT_NE(r.output.find("give the session after --"), std::string::npos) << r.output;
    r = test::run_cave("run --resume-frame 3 --no-render");
    EXPECT_EQ(r.status, 2) << r.output;
    EXPECT_NE(r.output.find("--resume-frame restarts a render cluster"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace cave
