#pragma once
// Desktop play from start to end: the start menu (unless a scenario was named), the session,
// and after it the end screen (the game over), the menu again (its "Quit to the menu"), the
// same scenario again (its "Restart", the end screen's "Try again"), or the end of the
// program (the window closed). `cave run --window` runs it for a live training session.
// The second session and those after it write to OUT/attempt-N (and a --record FILE to
// FILE-N.mcap): no session's report or recording overwrites another's.
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "cave/render/context.hpp"

namespace cave {

struct DesktopSessionEnd {
    int exit_code = 0;  // cave run's: not 0 ends the loop with it
    enum class How { closed, limit, finished, quit, restart } how = How::closed;
    std::filesystem::path out_dir;  // report.json and report.html
};
// Runs one `cave run` with these arguments (the loop adds --scenario and its choices).
using RunDesktopSession = std::function<DesktopSessionEnd(const std::vector<std::string>& argv)>;

struct DesktopLoopOptions {
    std::vector<std::string> argv;  // cave run's, as given
    std::optional<std::string> scenario;  // --scenario: straight in
    std::filesystem::path content;
    std::uint32_t width = 1280, height = 720;
    GpuOptions gpu;
};

int run_desktop_loop(const DesktopLoopOptions& options, const RunDesktopSession& run);

}  // namespace cave
