// Desktop play as a newcomer meets it: `cave run --scenario residential --window` in a real
// GLFW window under Xvfb, real key events sent by xdotool, the window's pixels taken with
// xwd. The HUD tells the player what to do with their own keys (E at a keyboard), and a
// keyboard-driven start -- walk up to the bathroom door, open it -- moves the game on.
#include <gtest/gtest.h>

#include <chrono>
#include <fstream>
#include <sstream>
#include <thread>

#include "cave/core/config.hpp"
#include "cave_cli.hpp"
#include "test_paths.hpp"
#include "xvfb.hpp"
#include "xwd_image.hpp"

namespace cave {

namespace {

std::string read_text(const std::filesystem::path& file) {
    std::ifstream in(file);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

// Waits (wall clock) until `file` contains `text`; false after `seconds`.
bool wait_for_text(const std::filesystem::path& file, const std::string& text, double seconds) {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    while (std::chrono::steady_clock::now() < deadline) {
        if (read_text(file).find(text) != std::string::npos) return true;
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    return false;
}

// Pixels of the HUD's instruction colour (a pale yellow) inside `rect` (x0, y0, x1, y1).
std::size_t instruction_pixels(const ImageRgba8& image, glm::uvec4 rect) {
    std::size_t n = 0;
    for (std::uint32_t y = rect.y; y < std::min(rect.w, image.height); ++y)
        for (std::uint32_t x = rect.x; x < std::min(rect.z, image.width); ++x) {
            const std::uint8_t* p = image.at(x, y);
            if (p[0] > 200 && p[1] > 190 && p[2] < 170) ++n;
        }
    return n;
}

bool have(const char* tool) { return std::system((std::string("command -v ") + tool + " >/dev/null 2>&1").c_str()) == 0; }

}  // namespace

TEST(DesktopPlay, TheHudNamesTheKeyboardsKeysAndTheKeyboardOpensTheDoor) {
    ASSERT_TRUE(have("xdotool")) << "xdotool is not installed (tools/setup installs it)";
    ASSERT_TRUE(have("xwd")) << "xwd is not installed (x11-apps; tools/setup installs it)";
    test::Xvfb display("1280x800x24");
    const auto out = test::output_dir("desktop-play");
    const auto log = out / "log.txt";
    // The session runs 20 s of real time in its window, then writes its report and ends.
    const std::string command = std::string(CAVE_BINARY) + " run --scenario residential --window --seconds 20 --size 1280x720 --no-records --out " +
                                out.string() + " > " + log.string() + " 2>&1 &";
    ASSERT_EQ(std::system(command.c_str()), 0);
    const std::string window = test::find_x_window("cave", 60000);
    ASSERT_FALSE(window.empty()) << read_text(log);

    // The first instruction names the keyboard's key, on the screen.
    ASSERT_TRUE(wait_for_text(log, "Open the door (E) and find it.", 60)) << read_text(log);
    std::this_thread::sleep_for(std::chrono::milliseconds(1500));  // a few frames presented
    const ImageRgba8 start = test::capture_x_window(window);
    write_png(out / "start.png", start);
    ASSERT_EQ(start.width, 1280u);
    ASSERT_EQ(start.height, 720u);
    EXPECT_GT(instruction_pixels(start, {190, 14, 1090, 110}), 1500u) << "no instruction text across the top (" << (out / "start.png") << ")";
    EXPECT_EQ(instruction_pixels(start, {0, 300, 1280, 560}), 0u) << "the instruction's colour elsewhere";

    // Walk up to the door (W, about 2.5 m: it stops us) and open it (E): the next
    // instruction sends us to the basement.
    ASSERT_EQ(std::system(("xdotool keydown --window " + window + " w sleep 2.5 keyup --window " + window + " w").c_str()), 0);
    ASSERT_EQ(std::system(("xdotool keydown --window " + window + " e sleep 0.3 keyup --window " + window + " e").c_str()), 0);
    EXPECT_TRUE(wait_for_text(log, "Fetch the fire extinguisher from the basement", 10)) << read_text(log);
    const ImageRgba8 opened = test::capture_x_window(window);
    write_png(out / "door-open.png", opened);

    ASSERT_TRUE(wait_for_text(log, "state-hash:", 90)) << read_text(log);
    const Json report = load_json_file(out / "report.json").root;
    bool door_opened = false;
    for (const Json& e : report["events"]) door_opened = door_opened || e["kind"] == "door_opened";
    EXPECT_TRUE(door_opened) << report["events"].dump();
}

}  // namespace cave
