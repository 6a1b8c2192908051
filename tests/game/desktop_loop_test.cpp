// The desktop's loop between the menus and the sessions, in real windows under Xvfb: after
// a game that is over, the end screen shows report.json's outcome, score and PASS; "Try
// again" plays the same scenario again, "Menu" opens the start menu. The sessions here are
// stand-ins that say how they ended (the real ones: desktop_play_test.cpp).
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <fstream>
#include <thread>

#include "cave/desktop/desktop_loop.hpp"
#include "cave/render/image.hpp"
#include "golden.hpp"
#include "screen_buttons.hpp"
#include "test_paths.hpp"
#include "xvfb.hpp"
#include "xwd_image.hpp"

namespace cave {

namespace {

// Waits for a window named cave showing a row of `count` buttons; its id and that row's
// buttons' centres (x) and y.
struct ButtonRow {
    std::string window;
    std::uint32_t y = 0;
    std::vector<std::uint32_t> lefts;
};
ButtonRow wait_for_buttons(std::size_t count, const std::filesystem::path& png) {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    while (std::chrono::steady_clock::now() < deadline) {
        std::this_thread::sleep_for(std::chrono::milliseconds(300));
        const std::string window = test::find_x_window("cave", 1000);
        if (window.empty()) continue;
        ImageRgba8 image;
        try {
            image = test::capture_x_window(window);
        } catch (const std::exception&) {
            continue;  // the window went before it was captured
        }
        if (const std::uint32_t y = test::row_of_buttons(image, count)) {
            write_png(png, image);
            return {window, y, test::button_columns(image, y)};
        }
    }
    return {};
}

void click(const ButtonRow& row, std::size_t index) {
    const std::string command = "xdotool mousemove --window " + row.window + " " + std::to_string(row.lefts.at(index) + 30) + " " +
                                std::to_string(row.y) + " sleep 0.3 mousedown 1 sleep 0.3 mouseup 1";
    EXPECT_EQ(std::system(command.c_str()), 0) << command;
}

void write_report(const std::filesystem::path& dir) {
    std::ofstream(dir / "report.json") << R"({"title": "Fire in a residential building", "outcome": "extinguished", "reason": "fire_out",
        "score": 92, "passed": true, "pass": {"pull": 30.8, "aim": 31.4, "squeeze": 32.2, "sweep": 34.3}})";
    std::ofstream(dir / "report.html") << "<html></html>";
}

}  // namespace

TEST(DesktopLoop, TheEndScreenShowsTheReportAndTryAgainPlaysTheScenarioAgain) {
    test::Xvfb display("1280x800x24");
    const auto out = test::output_dir("desktop-loop");
    write_report(out);
    std::vector<std::vector<std::string>> sessions;
    std::atomic<int> started{0};  // sessions run so far (the stand-in counts them)
    std::atomic<bool> done{false};
    const auto wait_for_sessions = [&](int n) {
        const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
        while (started < n && std::chrono::steady_clock::now() < deadline) std::this_thread::sleep_for(std::chrono::milliseconds(50));
        return started >= n;
    };
    // The player, on a thread of their own: the end screen's Try again, then (once the
    // second session has run, so that the first end screen is gone) its Menu, then the start
    // menu's Quit. A player who cannot go on ends the X server, so the loop's window fails
    // at once instead of waiting for a click that will not come.
    std::thread player([&] {
        const auto play = [&] {
            const ButtonRow end = wait_for_buttons(4, out / "end-screen.png");
            if (end.window.empty()) return "no end screen";
            click(end, 1);  // Try again
            if (!wait_for_sessions(2)) return "Try again did not start a session";
            const ButtonRow again = wait_for_buttons(4, out / "end-screen-2.png");
            if (again.window.empty()) return "no second end screen";
            click(again, 2);  // Menu
            const ButtonRow menu = wait_for_buttons(3, out / "start-menu.png");
            if (menu.window.empty()) return "no start menu";
            click(menu, 2);  // Quit
            return "";
        };
        const std::string problem = play();
        done = problem.empty();
        if (!done) {
            ADD_FAILURE() << problem;
            display.kill_server();
        }
    });
    DesktopLoopOptions options;
    options.argv = {"--window", "--scenario", "residential"};
    options.scenario = "residential";
    options.content = test::content("");
    int code = -1;
    try {
        code = run_desktop_loop(options, [&](const std::vector<std::string>& argv) {
            sessions.push_back(argv);
            ++started;
            DesktopSessionEnd end;
            end.how = DesktopSessionEnd::How::finished;
            end.out_dir = out;
            return end;
        });
    } catch (const std::exception& e) {
        ADD_FAILURE() << "the loop threw: " << e.what();
    }
    player.join();
    ASSERT_TRUE(done);
    EXPECT_EQ(code, 0);
    ASSERT_EQ(sessions.size(), 2u) << "the first session and Try again's";
    for (const auto& argv : sessions) {
        const auto scenario = std::find(argv.begin(), argv.end(), "--scenario");
        ASSERT_NE(scenario, argv.end());
        EXPECT_EQ(*(scenario + 1), "residential");
        EXPECT_EQ(std::count(argv.begin(), argv.end(), "--scenario"), 1);
    }
    // The second session writes beside the first, not over it.
    const auto out_option = std::find(sessions[1].begin(), sessions[1].end(), "--out");
    ASSERT_NE(out_option, sessions[1].end());
    EXPECT_NE((out_option + 1)->find("attempt-2"), std::string::npos) << *(out_option + 1);
    EXPECT_EQ(std::find(sessions[0].begin(), sessions[0].end(), "--out"), sessions[0].end());
    // The end screen as the player saw it: its title and score are there (white and green text).
    const ImageRgba8 shot = read_png(out / "end-screen.png");
    test::expect_golden(shot, std::filesystem::path(CAVE_SOURCE_DIR) / "tests/game/golden/desktop-end-screen.png");
    std::size_t green = 0;
    for (std::uint32_t y = 0; y < shot.height; ++y)
        for (std::uint32_t x = 0; x < shot.width; ++x) green += shot.at(x, y)[1] > 200 && shot.at(x, y)[0] < 150 ? 1u : 0u;
    EXPECT_GT(green, 300u) << "the passed score in green (" << (out / "end-screen.png") << ")";
}

}  // namespace cave
