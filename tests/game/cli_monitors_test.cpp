// Projector outputs under real X servers: `cave run --window --fullscreen` with a display
// whose screens name monitors opens a borderless full-screen window on each, showing its
// wall -- checked from outside with xwininfo (where the window is) and xwd (what it shows,
// against the same wall drawn headless). Xvfb has one output ("screen"); Xorg with the dummy
// driver gives three, the paper's 3072x768 desktop over three projectors, for the windows
// per monitor and for --span (one window over them all). And what a display asks of the GPU's
// presentation -- quad-buffer stereo, the hardware swap barrier -- checked (`cave
// display-check`) and, where lavapipe does not offer it, fallen back from with one message.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "cave/render/image.hpp"
#include "cave/warp/correction_files.hpp"
#include "cave_cli.hpp"
#include "test_paths.hpp"
#include "xorg_dummy.hpp"
#include "xvfb.hpp"
#include "xwd_image.hpp"

namespace {

using cave::ImageRgba8;
using cave::test::run_cave;
using Json = nlohmann::json;
namespace fs = std::filesystem;

// Nothing moves: what a window shows at any moment is what a headless frame shows.
fs::path static_scene(const fs::path& dir) {
    const Json scene = {
        {"name", "Still yard"},
        {"entities",
         Json::array({
             {{"name", "Sun"}, {"transform", {{"rotation_euler_deg", {-50, 30, 0}}}}, {"light", {{"type", "directional"}, {"intensity", 1.0}}}},
             {{"name", "Ground"},
              {"transform", {{"scale", {20, 1, 20}}}},
              {"mesh_renderer", {{"mesh", "plane"}, {"material", {{"base_color", {0.3, 0.5, 0.3}}}}}}},
             {{"name", "Red"},
              {"transform", {{"position", {-1.2, 1.2, -1.5}}}},
              {"mesh_renderer", {{"mesh", "cube"}, {"material", {{"base_color", {0.9, 0.1, 0.1}}}}}}},
             {{"name", "Blue"},
              {"transform", {{"position", {-1.6, 1.0, 0.5}}}},
              {"mesh_renderer", {{"mesh", "cube"}, {"material", {{"base_color", {0.1, 0.2, 0.9}}}}}}},
             {{"name", "Yellow"},
              {"transform", {{"position", {1.6, 1.4, 0.0}}}},
              {"mesh_renderer", {{"mesh", "cube"}, {"material", {{"base_color", {0.9, 0.8, 0.1}}}}}}},
         })}};
    fs::create_directories(dir);
    std::ofstream(dir / "still.json") << scene.dump(1);
    return dir / "still.json";
}

// Three 2.4 m walls around the trainee, each `width` x 768 in the output, side by side;
// `monitors`: what each names (null: nothing).
fs::path three_walls(const fs::path& dir, std::uint32_t width, const std::vector<Json>& monitors) {
    const double h = 1.2;
    const std::vector<std::array<std::array<double, 3>, 3>> corners = {
        {{{-h, 0, h}, {-h, 0, -h}, {-h, 2.4, h}}},  // left: lower left, lower right, upper left
        {{{-h, 0, -h}, {h, 0, -h}, {-h, 2.4, -h}}},  // front
        {{{h, 0, -h}, {h, 0, h}, {h, 2.4, -h}}},  // right
    };
    const char* names[] = {"left", "front", "right"};
    Json screens = Json::array();
    for (std::size_t i = 0; i < monitors.size(); ++i) {
        Json s = {{"name", names[i]},
                  {"lower_left", corners[i][0]},
                  {"lower_right", corners[i][1]},
                  {"upper_left", corners[i][2]},
                  {"viewport", {width * i, 0, width, 768}}};
        if (!monitors[i].is_null()) s["monitor"] = monitors[i];
        screens.push_back(s);
    }
    const Json display = {{"name", "walls"},
                          {"output", {{"width", width * monitors.size()}, {"height", 768}}},
                          {"head", {{"default_position", {0, 1.6, 0}}}},
                          {"screens", screens}};
    const fs::path file = dir / ("walls-" + std::to_string(monitors.size()) + ".json");
    std::ofstream(file) << display.dump(1);
    return file;
}

struct Geometry {
    int x = -1, y = -1, width = 0, height = 0;
};
Geometry window_geometry(const std::string& id) {
    Geometry g;
    if (FILE* p = popen(("xwininfo -id " + id + " 2>/dev/null").c_str(), "r")) {
        char line[256];
        while (std::fgets(line, sizeof line, p)) {
            std::sscanf(line, "  Absolute upper-left X: %d", &g.x);
            std::sscanf(line, "  Absolute upper-left Y: %d", &g.y);
            std::sscanf(line, "  Width: %d", &g.width);
            std::sscanf(line, "  Height: %d", &g.height);
        }
        pclose(p);
    }
    return g;
}

// The X ids of the windows whose title matches `pattern` (xdotool), once there are `count`.
std::vector<std::string> wait_for_windows(const std::string& pattern, std::size_t count) {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    std::vector<std::string> ids;
    while (std::chrono::steady_clock::now() < deadline) {
        ids.clear();
        if (FILE* p = popen(("xdotool search --name '" + pattern + "' 2>/dev/null").c_str(), "r")) {
            char buf[64];
            while (std::fgets(buf, sizeof buf, p)) ids.emplace_back(buf, std::strcspn(buf, "\n"));
            pclose(p);
        }
        if (ids.size() >= count) return ids;
        std::this_thread::sleep_for(std::chrono::milliseconds(200));
    }
    return ids;
}

// The share of pixels whose colour differs by more than 2 in a channel.
double differing(const ImageRgba8& a, const ImageRgba8& b) {
    if (a.width != b.width || a.height != b.height) return 1.0;
    std::size_t off = 0;
    for (std::size_t i = 0; i < a.pixels.size(); i += 4) {
        for (std::size_t c = 0; c < 3; ++c)
            if (std::abs(int{a.pixels[i + c]} - int{b.pixels[i + c]}) > 2) {
                ++off;
                break;
            }
    }
    return static_cast<double>(off) / (static_cast<double>(a.width) * static_cast<double>(a.height));
}

// The headless frame of `display` (and its walls, wall-NAME/frame_00000.png).
fs::path headless(const fs::path& display, const fs::path& scene, const fs::path& out) {
    const auto r =
        run_cave("run --display " + display.string() + " --scene " + scene.string() + " --frames 1 --wall-images --no-records --out " + out.string());
    EXPECT_EQ(r.status, 0) << r.output;
    return out;
}

// `cave run --window ...` in the background until `stop` (ending the X server) is called:
// at finish(), or when a failed assertion leaves the test early.
class WindowRun {
public:
    WindowRun(const std::string& args, std::function<void()> stop)
        : stop_(std::move(stop)), thread_([this, args] { result_ = run_cave("run --window --no-records --seconds 120 " + args); }) {}
    ~WindowRun() {
        if (thread_.joinable()) (void)finish();
    }
    cave::test::CliResult finish() {
        stop_();
        thread_.join();
        return result_;
    }

private:
    std::function<void()> stop_;
    cave::test::CliResult result_;
    std::thread thread_;
};

// A capture that is the same twice running: the window has drawn its frame.
ImageRgba8 settled_capture(const std::string& id) {
    ImageRgba8 last;
    for (int i = 0; i < 40; ++i) {
        std::this_thread::sleep_for(std::chrono::milliseconds(250));
        ImageRgba8 now;
        try {
            now = cave::test::capture_x_window(id);
        } catch (const std::exception&) {
            continue;
        }
        if (!last.pixels.empty() && differing(now, last) == 0.0) return now;
        last = std::move(now);
    }
    return last;
}

}  // namespace

TEST(Monitors, AFullScreenWindowCoversTheMonitorItsScreenNamesUnderXvfb) {
    cave::test::Xvfb x("1024x768x24");
    const fs::path out = cave::test::output_dir("monitors_xvfb");
    const fs::path scene = static_scene(out);
    // One wall, on Xvfb's only output by its name; drawn headless for the comparison.
    const fs::path display = three_walls(out, 1024, {"screen"});
    const fs::path reference = headless(display, scene, out / "headless");
    WindowRun run("--fullscreen --display " + display.string() + " --scene " + scene.string(), [&] { x.kill_server(); });  // --window implied
    const std::vector<std::string> ids = wait_for_windows("^cave$", 1);
    ASSERT_EQ(ids.size(), 1u);
    const Geometry g = window_geometry(ids[0]);
    EXPECT_EQ(g.x, 0);
    EXPECT_EQ(g.y, 0);
    EXPECT_EQ(g.width, 1024);
    EXPECT_EQ(g.height, 768);
    const ImageRgba8 shown = settled_capture(ids[0]);
    cave::write_png(out / "window.png", shown);
    EXPECT_LT(differing(shown, cave::read_png(reference / "wall-left" / "frame_00000.png")), 0.001)
        << "the window shows the wall as drawn headless (" << (out / "window.png") << ")";
    (void)run.finish();
}

TEST(Monitors, AMonitorThatIsNotThereIsAnErrorListingThoseThereAre) {
    cave::test::Xvfb x("1024x768x24");
    const fs::path out = cave::test::output_dir("monitors_missing");
    const fs::path display = three_walls(out, 1024, {"DP-3"});
    auto r = run_cave("run --fullscreen --frames 2 --no-records --display " + display.string());  // --window implied
    EXPECT_EQ(r.status, 1);
    EXPECT_NE(r.output.find("screen \"left\" of display \"walls\" names monitor \"DP-3\", which is not there; the monitors here: 0 \"screen\" "
                            "1024x768+0+0 (primary)"),
              std::string::npos)
        << r.output;
    const fs::path by_index = three_walls(out, 1024, {3});
    r = run_cave("run --window --fullscreen --frames 2 --no-records --display " + by_index.string());
    EXPECT_EQ(r.status, 1);
    EXPECT_NE(r.output.find("names monitor #3"), std::string::npos) << r.output;
    EXPECT_EQ(run_cave("run --fullscreen --no-render --frames 1").status, 2) << "a full-screen window and no rendering";
    EXPECT_EQ(run_cave("run --window --fullscreen --span --frames 1").status, 2);
}

TEST(Monitors, ThreeProjectorsEachShowTheirWallUnderXorgsDummyDriver) {
    const fs::path out = cave::test::output_dir("monitors_xorg");
    cave::test::XorgDummy x(3, "1024x768", out / "xorg");
    if (!x.available()) GTEST_SKIP() << x.why_not();
    const fs::path scene = static_scene(out);
    const fs::path display = three_walls(out, 1024, {"DUMMY0", 1, "DUMMY2"});  // by name and by index
    const fs::path reference = headless(display, scene, out / "headless");
    WindowRun run("--fullscreen --display " + display.string() + " --scene " + scene.string(), [&] { x.kill_server(); });
    const std::vector<std::string> ids = wait_for_windows("^cave", 3);
    ASSERT_EQ(ids.size(), 3u) << run.finish().output;
    int covered = 0;
    for (const std::string& id : ids) {
        const Geometry g = window_geometry(id);
        EXPECT_EQ(g.y, 0);
        EXPECT_EQ(g.width, 1024);
        EXPECT_EQ(g.height, 768);
        ASSERT_TRUE(g.x == 0 || g.x == 1024 || g.x == 2048) << g.x;
        covered |= 1 << (g.x / 1024);
        const char* wall = g.x == 0 ? "left" : g.x == 1024 ? "front" : "right";
        const ImageRgba8 shown = settled_capture(id);
        cave::write_png(out / (std::string("window-") + wall + ".png"), shown);
        EXPECT_LT(differing(shown, cave::read_png(reference / (std::string("wall-") + wall) / "frame_00000.png")), 0.001)
            << "monitor at x " << g.x << " shows the " << wall << " wall";
    }
    EXPECT_EQ(covered, 7) << "one window on each monitor";
    (void)run.finish();
}

TEST(Monitors, OneWindowSpansThePapersDesktopOfThreeProjectors) {
    const fs::path out = cave::test::output_dir("monitors_span");
    cave::test::XorgDummy x(3, "1024x768", out / "xorg");
    if (!x.available()) GTEST_SKIP() << x.why_not();
    const fs::path scene = static_scene(out);
    const fs::path display = three_walls(out, 1024, {nullptr, nullptr, nullptr});
    const fs::path reference = headless(display, scene, out / "headless");
    WindowRun run("--span --display " + display.string() + " --scene " + scene.string(), [&] { x.kill_server(); });
    const std::vector<std::string> ids = wait_for_windows("^cave$", 1);
    ASSERT_EQ(ids.size(), 1u);
    const Geometry g = window_geometry(ids[0]);
    EXPECT_EQ(g.x, 0);
    EXPECT_EQ(g.y, 0);
    EXPECT_EQ(g.width, 3072);
    EXPECT_EQ(g.height, 768);
    const ImageRgba8 shown = settled_capture(ids[0]);
    cave::write_png(out / "window.png", shown);
    EXPECT_LT(differing(shown, cave::read_png(reference / "frame_00000.png")), 0.001);
    (void)run.finish();
}

// What lavapipe under Xvfb offers a window: one image layer (no quad-buffer stereo) and no
// VK_NV_present_barrier; display-check says so, and fails a display that asks for either.
TEST(Presentation, DisplayCheckSaysWhatTheGpuOffersAWindow) {
    cave::test::Xvfb x("1024x768x24");
    const fs::path out = cave::test::output_dir("display_check");
    auto r = run_cave("display-check --json", false);
    ASSERT_EQ(r.status, 0) << r.output;
    Json j = Json::parse(r.output);
    EXPECT_NE(j["device"].get<std::string>().find("llvmpipe"), std::string::npos) << j.dump();
    ASSERT_EQ(j["monitors"].size(), 1u);
    EXPECT_EQ(j["monitors"][0]["name"], "screen");
    EXPECT_EQ(j["monitors"][0]["width"], 1024);
    EXPECT_FALSE(j["quad_buffer"]["asked"].get<bool>());
    EXPECT_FALSE(j["quad_buffer"]["offered"].get<bool>());
    EXPECT_EQ(j["quad_buffer"]["max_image_array_layers"], 1);
    EXPECT_NE(j["quad_buffer"]["reason"].get<std::string>().find("maxImageArrayLayers is 1; quad-buffer stereo needs 2"), std::string::npos);
    EXPECT_FALSE(j["present_barrier"]["offered"].get<bool>());
    EXPECT_NE(j["present_barrier"]["reason"].get<std::string>().find("does not offer VK_NV_present_barrier"), std::string::npos)
        << j["present_barrier"].dump();
    EXPECT_TRUE(j["ok"].get<bool>());
    // A display asking for quad-buffer stereo and a monitor that is not there.
    Json display = Json::parse(std::ifstream(three_walls(out, 1024, {"screen", "DP-9"})));
    display["stereo"] = {{"mode", "quad_buffer"}};
    std::ofstream(out / "quad.json") << display.dump();
    r = run_cave("display-check --display " + (out / "quad.json").string());
    EXPECT_EQ(r.status, 1) << r.output;
    EXPECT_NE(r.output.find("screen front: monitor \"DP-9\", NOT THERE"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("problem: the display asks for quad-buffer stereo"), std::string::npos) << r.output;
}

// A quad-buffer display where the window cannot have it: one clear message, then mono;
// headless, the two eyes are written as pairs are.
TEST(Presentation, QuadBufferStereoFallsBackToMonoWithOneMessage) {
    cave::test::Xvfb x("1024x768x24");
    const fs::path out = cave::test::output_dir("quad_buffer");
    const fs::path scene = static_scene(out);
    Json display = Json::parse(std::ifstream(three_walls(out, 1024, {nullptr})));
    display["stereo"] = {{"mode", "quad_buffer"}, {"ipd", 0.065}};
    std::ofstream(out / "quad.json") << display.dump();
    const std::string quad = (out / "quad.json").string();
    auto r = run_cave("run --window --frames 3 --no-records --display " + quad + " --scene " + scene.string());
    ASSERT_EQ(r.status, 0) << r.output;
    const std::string message = "quad-buffer stereo: llvmpipe";
    const std::size_t first = r.output.find(message);
    ASSERT_NE(first, std::string::npos) << r.output;
    EXPECT_EQ(r.output.find(message, first + 1), std::string::npos) << "said once";
    EXPECT_NE(r.output.find("maxImageArrayLayers is 1; quad-buffer stereo needs 2); showing mono"), std::string::npos) << r.output;
    r = run_cave("run --frames 1 --no-records --display " + quad + " --scene " + scene.string() + " --out " + (out / "headless").string());
    ASSERT_EQ(r.status, 0) << r.output;
    const ImageRgba8 left = cave::read_png(out / "headless" / "frame_00000-left.png");
    const ImageRgba8 right = cave::read_png(out / "headless" / "frame_00000-right.png");
    EXPECT_GT(differing(left, right), 0.001) << "two eyes, 6.5 cm apart";
}

// `cave warp-check`: the test pattern through each screen's correction (a JSON grid here:
// the image shrunk into the middle half), beside the pattern; a bad grid names its file.
TEST(Presentation, WarpCheckDrawsThePatternThroughEachScreensCorrection) {
    const fs::path out = cave::test::output_dir("warp_check");
    std::ofstream(out / "front.json") << R"({"warp": {"columns": 2, "rows": 2, "points": [[-0.5, -0.5], [1.5, -0.5], [-0.5, 1.5], [1.5, 1.5]]}})";
    Json display = Json::parse(std::ifstream(three_walls(out, 256, {nullptr, nullptr})));
    display["output"]["height"] = 192;
    for (auto& s : display["screens"]) s["viewport"][3] = 192;
    display["screens"][1]["correction"] = "front.json";
    std::ofstream(out / "display.json") << display.dump();
    auto r = run_cave("warp-check --json --display " + (out / "display.json").string() + " --out " + (out / "check").string(), false);
    ASSERT_EQ(r.status, 0) << r.output;
    const Json j = Json::parse(r.output);
    ASSERT_EQ(j["screens"].size(), 2u);
    EXPECT_TRUE(j["screens"][0]["correction"].is_null());
    EXPECT_TRUE(j["screens"][1]["warp"].get<bool>());
    const ImageRgba8 pattern = cave::read_png(out / "check" / "front-pattern.png");
    const ImageRgba8 shown = cave::read_png(out / "check" / "front.png");
    EXPECT_EQ(cave::read_png(out / "check" / "left.png").pixels, cave::read_png(out / "check" / "left-pattern.png").pixels);
    // The pattern's centre stays at the centre; its corner went to the middle half's corner.
    EXPECT_EQ(pattern.at(128, 96)[1], 255);
    EXPECT_GT(shown.at(128, 96)[1], 150) << "the centre crosshair (half a pixel over at twice the scale)";
    EXPECT_LT(shown.at(128, 96)[0], 60);
    EXPECT_EQ(shown.at(10, 10)[0], 0) << "outside the middle half: nothing";
    std::ofstream(out / "front.json") << R"({"warp": {"columns": 2, "rows": 2, "points": [[0, 0]]}})";
    r = run_cave("warp-check --display " + (out / "display.json").string() + " --out " + (out / "check").string());
    EXPECT_EQ(r.status, 1);
    EXPECT_NE(r.output.find("front.json: /warp/points: expected 2 x 2 points, got 1"), std::string::npos) << r.output;
}

// The GPU's correction pass in a session: the identity gives the frame back bit for bit, and
// an analytic warp with a blend gives what the CPU reference makes of the uncorrected frame.
TEST(Presentation, SessionsDrawThroughTheCorrectionAsTheCpuReferenceDoes) {
    const fs::path out = cave::test::output_dir("warp_session");
    const fs::path scene = static_scene(out);
    Json display = Json::parse(std::ifstream(three_walls(out, 256, {nullptr, nullptr, nullptr})));
    display["output"] = {{"width", 3 * 256 + 64}, {"height", 192}};  // a black stripe at the right
    for (auto& s : display["screens"]) s["viewport"][3] = 192;
    const auto run = [&](const std::string& name, const Json& d) {
        std::ofstream(out / (name + "-display.json")) << d.dump();
        const auto r = run_cave("run --frames 1 --no-records --display " + (out / (name + "-display.json")).string() + " --scene " + scene.string() +
                                " --out " + (out / name).string());
        EXPECT_EQ(r.status, 0) << r.output;
        return cave::read_png(out / name / "frame_00000.png");
    };
    const ImageRgba8 plain = run("plain", display);
    // The identity as a JSON grid: bit for bit.
    std::ofstream(out / "identity.json") << R"({"warp": {"columns": 3, "rows": 3, "points": [[0, 0], [0.5, 0], [1, 0], [0, 0.5], [0.5, 0.5],
        [1, 0.5], [0, 1], [0.5, 1], [1, 1]]}})";
    Json identity = display;
    for (auto& s : identity["screens"]) s["correction"] = "identity.json";
    EXPECT_EQ(run("identity", identity).pixels, plain.pixels);
    // The front wall bowed and shifted, its right edge blended out; the others as drawn.
    Json points = Json::array();
    for (int y = 0; y < 9; ++y)
        for (int x = 0; x < 9; ++x) {
            const double s = x / 8.0, t = y / 8.0;
            points.push_back({s + 0.06 * (t - 0.5) + 0.05 * (s - 0.5) * (s - 0.5), t + 0.04 * std::sin(3.14159265 * s) - 0.02});
        }
    const Json grid = {{"warp", {{"columns", 9}, {"rows", 9}, {"points", points}}},
                       {"blend", {{"columns", 3}, {"rows", 2}, {"weights", {1, 1, 0.2, 1, 1, 0.2}}}}};
    std::ofstream(out / "front.json") << grid.dump();
    Json warped = display;
    warped["screens"][1]["correction"] = "front.json";
    const ImageRgba8 gpu = run("warped", warped);
    const cave::ScreenCorrection correction = cave::load_correction_json(out / "front.json");
    const ImageRgba8 cpu = cave::correct_image(correction, cave::crop_image(plain, 256, 0, 256, 192), 256, 192);
    const ImageRgba8 front = cave::crop_image(gpu, 256, 0, 256, 192);
    const cave::ImageDifference diff = cave::compare_images(front, cpu, 1);
    EXPECT_GT(diff.fraction_within, 0.999) << "within one level of the CPU reference (max difference " << diff.max_channel_difference << ")";
    cave::write_png(out / "front-gpu.png", front);
    cave::write_png(out / "front-cpu.png", cpu);
    EXPECT_EQ(cave::crop_image(gpu, 0, 0, 256, 192).pixels, cave::crop_image(plain, 0, 0, 256, 192).pixels) << "the left wall as drawn";
    EXPECT_EQ(cave::crop_image(gpu, 768, 0, 64, 192).pixels, cave::crop_image(plain, 768, 0, 64, 192).pixels) << "the stripe black";
    // A bad correction file stops the session with its name and field.
    std::ofstream(out / "front.json") << R"({"blend": {"columns": 2, "rows": 2, "weights": [1, 1, 1]}})";
    const auto r = run_cave("run --frames 1 --no-records --display " + (out / "warped-display.json").string() + " --out " + (out / "bad").string());
    EXPECT_EQ(r.status, 1);
    EXPECT_NE(r.output.find("front.json: /blend/weights: expected 2 x 2 weights, got 3"), std::string::npos) << r.output;
}

// The same correction in a window: what the window shows is the headless corrected frame.
TEST(Presentation, AWindowDrawsThroughTheCorrectionToo) {
    cave::test::Xvfb x("1024x768x24");
    const fs::path out = cave::test::output_dir("warp_window");
    const fs::path scene = static_scene(out);
    Json display = Json::parse(std::ifstream(three_walls(out, 256, {nullptr, nullptr, nullptr})));
    display["output"]["height"] = 192;
    for (auto& s : display["screens"]) s["viewport"][3] = 192;
    std::ofstream(out / "front.json") << R"({"warp": {"columns": 2, "rows": 2, "points": [[0.1, 0], [1, 0.1], [0, 0.9], [0.9, 1]]},
        "blend": {"columns": 2, "rows": 2, "weights": [1, 0.3, 1, 0.3]}})";
    display["screens"][1]["correction"] = "front.json";
    std::ofstream(out / "display.json") << display.dump();
    const std::string args = "--display " + (out / "display.json").string() + " --scene " + scene.string();
    ASSERT_EQ(run_cave("run --frames 1 --no-records --out " + (out / "headless").string() + " " + args).status, 0);
    const ImageRgba8 expected = cave::read_png(out / "headless" / "frame_00000.png");
    WindowRun run(args, [&] { x.kill_server(); });
    const std::vector<std::string> ids = wait_for_windows("^cave$", 1);
    ASSERT_EQ(ids.size(), 1u);
    const ImageRgba8 shown = settled_capture(ids[0]);
    cave::write_png(out / "window.png", shown);
    EXPECT_LT(differing(shown, expected), 0.001) << (out / "window.png");
}
