// `cave debrief`: any recorded session, replayed deterministically with snapshots every few
// seconds, behind the console's page in debrief mode -- the session's timeline, a scrub
// bar, play at 1x, 2x or 1/2x, the state and the walls at any moment (game/debrief). Or,
// with --export, one moment's walls and state written to files.
#include <pthread.h>

#include <csignal>
#include <fstream>
#include <iostream>

#include "cave/console/console_requests.hpp"
#include "cave/console/console_server.hpp"
#include "cave/debrief/debrief_backend.hpp"
#include "cave/debrief/debrief_replay.hpp"
#include "cave/debrief/replay_worker.hpp"
#include "cave/options/args.hpp"
#include "cave/options/render_options.hpp"
#include "cave/records/record_store.hpp"
#include "commands.hpp"

namespace cave {

namespace {

constexpr const char* usage = R"(usage: cave debrief [FILE.mcap] [--console [ADDR:]PORT] [--console-token T] [--records FILE]
                    [--size WxH] [--fps F] [--content DIR] [--snapshot-every S]
       cave debrief FILE.mcap --export SECONDS --out DIR [--size WxH] [--fps F] [--content DIR]

Replays a recorded session (what cave run --record or cave record wrote) and serves the
instructor's console in debrief mode: the session's events on a timeline, a scrub bar, play
or pause at 1x, 2x or 1/2x, and at any moment the state and each wall's image. It prints
  console: http://HOST:PORT/?token=TOKEN
and serves until it is stopped (Ctrl-C). A wall's image at session time S is frame
round(S x fps) of the replay, the same bytes cave run --replay FILE --wall-images writes
for that frame (at the same --size and --fps). The console's records page opens any
recorded session of the training records in the debrief; without FILE the console starts
on the records page.

  --console [ADDR:]PORT  where to listen (default 127.0.0.1 and a free port)
  --console-token T      the token the API asks for (default: 128 random bits)
  --records FILE         the training records the console's records page lists (default
                         $XDG_DATA_HOME/cave/records.sqlite)
  --size WxH             the frames' size (as for cave run: the display scaled to W wide)
  --fps F                the frames' rate (default 30, cave run's)
  --snapshot-every S     session seconds between the replay's snapshots (default 5): a seek
                         replays at most this much
  --export SECONDS       instead of serving: write that moment's walls (DIR/wall-NAME.png)
                         and state (DIR/state.json) to --out DIR
  --content DIR          the content folder
)";

const cli::OptionSpec spec{
    {"console", "console-token", "records", "size", "fps", "content", "snapshot-every", "export", "out", "replay-worker"}, {"help"}, 1};

debrief::DebriefOptions debrief_options(const cli::Args& args) {
    debrief::DebriefOptions o;
    if (!args.positional().empty()) o.recording = args.positional().front();
    o.content = args.value("content");
    if (const auto size = args.value("size")) o.size = parse_size(*size);
    o.fps = args.number_or("fps", 30, 1, 1000);
    o.snapshot_every_s = args.number_or("snapshot-every", 5, 0.1, 3600);
    return o;
}

int export_moment(debrief::DebriefReplay& replay, double t, const std::filesystem::path& out) {
    if (replay.after_end(t))
        throw cli::UsageError("--export " + std::to_string(t) + ": the session lasts " + std::to_string(replay.duration_s()) + " s");
    const std::uint64_t frame = replay.frame_at(t);
    std::filesystem::create_directories(out);
    std::ofstream(out / "state.json") << replay.state(frame) << "\n";
    for (const auto& wall : replay.info()["walls"]) {
        const std::string name = wall.get<std::string>();
        const std::filesystem::path file = out / ("wall-" + name + ".png");
        std::ofstream png(file, std::ios::binary);
        png << replay.wall_png(frame, name);
        if (!png) throw std::runtime_error(file.string() + ": cannot write");
    }
    std::cout << "frame " << frame << " (t = " << static_cast<double>(frame) / replay.info()["fps"].get<double>() << " s) of "
              << replay.options().recording.string() << " to " << out.string() << "\n";
    return 0;
}

}  // namespace

int cmd_debrief(const std::vector<std::string>& argv) {
    const cli::Args args(argv, spec);
    if (args.flag("help")) {
        std::cout << usage;
        return 0;
    }
    debrief::DebriefOptions options = debrief_options(args);
    if (const auto fd = args.value("replay-worker")) return debrief::run_replay_worker(options, std::stoi(*fd));  // the replay process
    ConsoleSettings settings;
    if (const auto address = args.value("console")) {
        try {
            parse_console_address(*address, settings);
        } catch (const std::invalid_argument& e) {
            throw cli::UsageError(e.what());
        }
    }
    if (const auto token = args.value("console-token")) {
        if (const auto problem = console_token_problem(*token)) throw cli::UsageError("--console-token: " + *problem);
        settings.token = *token;
    }
    if (args.value("export") && !args.value("out")) throw cli::UsageError("--export SECONDS writes to --out DIR");
    if (args.value("export") && options.recording.empty())
        throw cli::UsageError("--export SECONDS needs the recording: cave debrief FILE.mcap --export ...");
    const bool exporting = args.value("export").has_value();
    const double export_at = args.number_or("export", 0, 0, 1e9);
    settings.records = args.value("records") ? std::filesystem::path(*args.value("records")) : RecordStore::default_path();

    // DebriefError: the recording's problem.
    auto replay = options.recording.empty() ? nullptr : std::make_shared<debrief::DebriefReplay>(options);
    if (exporting) return export_moment(*replay, export_at, *args.value("out"));

    // SIGINT and SIGTERM end the server: waited for here, blocked on every other thread
    // (the server's threads inherit the mask).
    sigset_t stop;
    sigemptyset(&stop);
    sigaddset(&stop, SIGINT);
    sigaddset(&stop, SIGTERM);
    pthread_sigmask(SIG_BLOCK, &stop, nullptr);
    ConsoleServer server(settings, debrief::make_debrief_backend(options, replay));
    if (replay) {
        const Json& info = replay->info();
        std::cout << "debrief: " << options.recording.string() << ", " << info["duration_s"].get<double>() << " s, " << info["events"].size()
                  << " events, " << info["snapshots"]["count"].get<std::size_t>() << " snapshots" << std::endl;
    } else {
        std::cout << "debrief: the sessions of " << settings.records->string() << " (the records page opens them)" << std::endl;
    }
    std::cout << "console: " << server.url() << std::endl;
    int signal = 0;
    sigwait(&stop, &signal);
    return 0;
}

}  // namespace cave
