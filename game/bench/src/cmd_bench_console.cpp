// `cave bench console`: what the instructor's console costs a session -- the same headless
// rendered scenario session with its console, by turns with nobody on it and with a real
// browser (headless Chromium through tools/console-check) watching it, the frame loop's wall
// time of each (summary.json's wall_seconds), median of N runs each and their ratio.
#include <cstdio>
#include <fstream>
#include <iostream>
#include <thread>
#include <sys/wait.h>

#include "cave/bench/bench_commands.hpp"
#include "cave/core/config.hpp"
#include "cave/options/args.hpp"
#include "cave/options/bench_stats.hpp"
#include "cave/options/content_paths.hpp"
#include "shell_quote.hpp"

namespace cave {

namespace {

constexpr const char* usage = R"(usage: cave bench console [--runs N] [--out DIR] [--json FILE] [--size WxH] [--every N] [--browser-nice N]

Runs the residential scenario with the scripted trainee (--bot pass), headless and
rendered (--size, default 768x192, every --every'th frame, default 3) with its console
(--console 0), 2N times by turns: with nobody on the console, and with a browser -- Debian's
chromium, headless, through tools/console-check (tools/setup installs it) -- watching it
from the session's start to its end. Prints the frame loop's wall time of each run, the
medians and with / without (the issue's target: within 5 %).

  --runs N          runs of each (default 5)
  --browser-nice N  the browser's priority on this machine (default 19: low, as
                    docs/instructor.md advises for a browser beside the session; every
                    thread, and Chromium's own scheduler autogroups); 0: a plain browser
  --out DIR         the sessions' folders (default out/bench-console)
  --json FILE       the numbers as JSON
)";

struct Ran {
    double wall_seconds = 0;
    std::string state_hash;
};

// One session; with a browser, Chromium is started (and idle) before the session and opens
// its console as soon as the URL is printed.
Ran run_session(const std::string& exe, const std::vector<std::string>& args, const std::filesystem::path& dir, const std::filesystem::path& checker,
                int browser_nice) {
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir / "browser");
    FILE* browser = nullptr;
    if (!checker.empty()) {
        // At low priority: every thread (nice, inherited) and Chromium's own scheduler
        // autogroups (check.mjs: CONSOLE_CHECK_NICE).
        const std::string watch = "CONSOLE_CHECK_NICE=" + std::to_string(browser_nice) + " nice -n " + std::to_string(browser_nice) + " node " +
                                  shell_quote(checker.string()) + " watch - " + shell_quote((dir / "browser").string()) + " > " +
                                  shell_quote((dir / "browser" / "result.json").string()) + " 2>&1";
        browser = popen(watch.c_str(), "w");
        if (!browser) throw std::runtime_error("bench console: cannot start the browser");
        for (int i = 0; i < 600 && !std::filesystem::exists(dir / "browser" / "ready"); ++i)
            std::this_thread::sleep_for(std::chrono::milliseconds(50));
        if (!std::filesystem::exists(dir / "browser" / "ready"))
            throw std::runtime_error("bench console: the browser did not start (see " + (dir / "browser").string() + ")");
    }
    std::string command = shell_quote(exe);
    for (const std::string& a : args) command += " " + shell_quote(a);
    command += " --out " + shell_quote(dir.string()) + " 2>&1";
    FILE* session = popen(command.c_str(), "r");
    if (!session) throw std::runtime_error("bench console: cannot start " + exe);
    std::string output;
    char line[4096];
    while (std::fgets(line, sizeof line, session)) {
        output += line;
        const std::string l = line;
        if (browser && l.rfind("console: ", 0) == 0) {
            std::fputs(l.substr(9).c_str(), browser);
            std::fflush(browser);
        }
    }
    const int status = pclose(session);
    if (browser) {
        const int b = pclose(browser);
        if (!WIFEXITED(b) || WEXITSTATUS(b) != 0)
            throw std::runtime_error("bench console: the browser could not watch the session (see " + (dir / "browser" / "result.json").string() +
                                     ")");
    }
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) throw std::runtime_error("bench console: the session failed:\n" + output);
    const Json summary = load_json_file(dir / "summary.json").root;
    return {summary["wall_seconds"].get<double>(), summary["state_hash"].get<std::string>()};
}

}  // namespace

int cmd_bench_console(const std::vector<std::string>& argv) {
    const cli::Args args(argv, {{"runs", "out", "json", "size", "every", "content", "browser-nice"}, {"help"}, 0});
    if (args.flag("help")) {
        std::cout << usage;
        return 0;
    }
    const int runs = static_cast<int>(args.integer_or("runs", 5, 1, 100));
    const int browser_nice = static_cast<int>(args.integer_or("browser-nice", 19, 0, 19));
    const std::filesystem::path out = args.value_or("out", "out/bench-console");
    const std::filesystem::path content = find_content_dir(args.value("content"));
    const std::filesystem::path checker = content.parent_path() / "tools" / "console-check" / "check.mjs";
    if (!std::filesystem::exists(checker.parent_path() / "node_modules" / "puppeteer-core"))
        throw std::runtime_error("bench console: " + checker.parent_path().string() + " has no node_modules (run tools/setup)");
    const std::string exe = std::filesystem::canonical("/proc/self/exe").string();
    const std::vector<std::string> session = {"run",
                                              "--scenario",
                                              "residential",
                                              "--bot",
                                              "pass",
                                              "--size",
                                              args.value_or("size", "768x192"),
                                              "--every",
                                              args.value_or("every", "3"),
                                              "--no-records",
                                              "--console",
                                              "0",
                                              "--content",
                                              content.string()};
    std::vector<double> without, with;
    std::string hash;
    std::cout << "cave bench console: residential --bot pass, " << args.value_or("size", "768x192") << " every " << args.value_or("every", "3")
              << ", " << runs << " runs each, by turns, the browser at nice " << browser_nice << "\n";
    for (int r = 0; r < runs; ++r)
        for (const bool browser : {false, true}) {
            const auto dir = out / ((browser ? "with-browser-" : "without-") + std::to_string(r));
            const Ran ran = run_session(exe, session, dir, browser ? checker : std::filesystem::path(), browser_nice);
            if (!hash.empty() && ran.state_hash != hash)
                throw std::runtime_error("bench console: the state hash changed with a browser on the console");
            hash = ran.state_hash;
            (browser ? with : without).push_back(ran.wall_seconds);
            std::printf("  run %d %-13s %.3f s\n", r + 1, browser ? "with browser" : "without", ran.wall_seconds);
        }
    const double a = median(without), b = median(with);
    std::printf("median without a browser %.3f s, with one %.3f s: with / without = %.3f (state hash %s in every run)\n", a, b, b / a, hash.c_str());
    if (const auto file = args.value("json")) {
        const Json j = {{"runs", runs},          {"browser_nice", browser_nice}, {"without_s", without}, {"with_browser_s", with},
                        {"median_without_s", a}, {"median_with_browser_s", b},   {"ratio", b / a},       {"state_hash", hash}};
        std::ofstream(*file) << j.dump(2) << "\n";
    }
    return 0;
}

}  // namespace cave
