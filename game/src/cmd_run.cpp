#include <cstdio>
#include <limits>
#include <fstream>
#include <iostream>

#include "cave/core/config.hpp"
#include "cli.hpp"
#include "commands.hpp"
#include "content_paths.hpp"
#include "demo_session.hpp"

namespace cave {

namespace {
constexpr const char* run_usage = R"(usage: cave run [options]

Runs a session headless on a manual clock and prints its summary and state hash.
Until the game exists the session is the demo scene; rendering its frames to PNG
arrives with the renderer.

options:
  --scene FILE       scene to run (default: <content>/scenes/demo.json)
  --seconds S        simulated duration in seconds (default 5)
  --fps F            presentation frames per second (default 60)
  --step-ms MS       fixed simulation step in milliseconds (default 10)
  --seed N           random seed (default 1)
  --threads N        worker threads, 0 = all cores (default 0)
  --out DIR          also write DIR/summary.json
  --content DIR      content folder (default: found next to the program)
  --json             print the summary as JSON instead of text
  -h, --help         this text
)";
}  // namespace

int cmd_run(const std::vector<std::string>& argv) {
    const cli::Args args(argv, {{"scene", "seconds", "fps", "step-ms", "seed", "threads", "out", "content"}, {"help", "json"}, 0});
    if (args.flag("help")) {
        std::cout << run_usage;
        return 0;
    }
    SessionConfig config;
    const auto content = find_content_dir(args.value("content"));
    config.scene = args.value_or("scene", (content / "scenes" / "demo.json").string());
    config.seconds = args.number_or("seconds", 5.0, 0.0, 86400.0);
    config.fps = args.number_or("fps", 60.0, 1.0, 1000.0);
    config.clock.step = seconds_to_ns(args.number_or("step-ms", 10.0, 0.1, 1000.0) * 1e-3);
    config.seed = static_cast<std::uint64_t>(args.integer_or("seed", 1, 0, std::numeric_limits<long long>::max()));
    config.threads = static_cast<unsigned>(args.integer_or("threads", 0, 0, 256));

    DemoSession session(config);
    const SessionResult r = session.run();

    Json summary = {
        {"scene", r.scene_name},
        {"scene_file", config.scene.string()},
        {"entities", r.entities},
        {"frames", r.frames},
        {"fps", config.fps},
        {"fixed_steps", r.fixed_steps},
        {"step_ms", static_cast<double>(config.clock.step) * 1e-6},
        {"simulated_seconds", r.simulated_seconds},
        {"dropped_seconds", r.dropped_seconds},
        {"seed", config.seed},
        {"threads", r.threads},
        {"state_hash", hex64(r.state_hash)},
    };
    if (auto out = args.value("out")) {
        std::error_code ec;
        std::filesystem::create_directories(*out, ec);
        const auto path = std::filesystem::path(*out) / "summary.json";
        std::ofstream file(path);
        if (!file || !(file << summary.dump(2) << "\n")) {
            std::cerr << "cave run: cannot write " << path.string() << "\n";
            return 1;
        }
    }
    if (args.flag("json")) {
        std::cout << summary.dump(2) << "\n";
    } else {
        std::cout << "cave run: scene \"" << r.scene_name << "\" (" << config.scene.string() << "), " << r.entities << " entities\n"
                  << "  " << r.frames << " frames at " << config.fps << " Hz, " << r.fixed_steps << " fixed steps of "
                  << static_cast<double>(config.clock.step) * 1e-6 << " ms (" << r.simulated_seconds << " s simulated), "
                  << r.threads << " threads, seed " << config.seed << "\n"
                  << "  state hash " << hex64(r.state_hash) << "\n";
        if (auto out = args.value("out")) std::cout << "  wrote " << (std::filesystem::path(*out) / "summary.json").string() << "\n";
    }
    return 0;
}

}  // namespace cave
