// `cave run`: the options parsed (game/run/run_options), the session planned
// (run_plan), run (game/session), and reported (run_report). Under mpirun with --cluster
// every rank runs this; an error on one rank ends the whole job.
#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <chrono>
#include <fstream>
#include <iostream>
#include <thread>

#include "cave/cluster/mpi_link.hpp"
#include "cave/desktop/desktop_loop.hpp"
#include "cave/options/content_paths.hpp"
#include "cave/play/training_game.hpp"
#include "cave/export/foxglove_session.hpp"
#include "cave/options/args.hpp"
#include "cave/record/ring_recorder.hpp"
#include "cave/render/context.hpp"
#include "cave/run/run_console.hpp"
#include "cave/run/run_options.hpp"
#include "cave/run/run_plan.hpp"
#include "cave/run/run_report.hpp"
#include "cave/session/cluster_launcher.hpp"
#include "cave/session/session.hpp"
#include "commands.hpp"

namespace cave {

namespace {

// SIGUSR1 with --record-ring: keep what the ring holds (read by the session every step).
volatile std::sig_atomic_t g_keep = 0;
void on_keep(int) { g_keep = 1; }

// Which process is which rank: for an operator (and the test that kills one).
void write_rank_pid(const std::filesystem::path& out_dir, std::uint32_t rank) {
    std::error_code ec;
    std::filesystem::create_directories(out_dir, ec);
    const auto pid_file = out_dir / ("cluster-rank-" + std::to_string(rank) + ".pid");
    std::ofstream(pid_file.string() + ".tmp") << getpid() << "\n";
    std::filesystem::rename(pid_file.string() + ".tmp", pid_file, ec);  // whole, or not at all
}

// Desktop play (a live training session in a window, not scripted by --frames or
// --seconds): the start menu, the sessions and the end screen (game/desktop).
bool desktop_play(const RunOptions& o) {
    return o.window && !o.help && !o.replay && !o.bot && !o.scene && !o.frames && !o.seconds && !o.resume_from && !o.cluster;
}

int run_session(const std::vector<std::string>& argv, MpiLink* link, DesktopSessionEnd* desktop_end = nullptr);

int run_desktop(const std::vector<std::string>& argv, const RunOptions& options) {
    DesktopLoopOptions loop;
    loop.argv = argv;
    loop.scenario = options.scenario;
    loop.content = find_content_dir(options.content);
    if (options.size) std::tie(loop.width, loop.height) = *options.size;
    loop.gpu = options.gpu;
    return run_desktop_loop(loop, [](const std::vector<std::string>& session_argv) {
        DesktopSessionEnd end;
        end.exit_code = run_session(session_argv, nullptr, &end);
        return end;
    });
}

int run_session(const std::vector<std::string>& argv, MpiLink* link, DesktopSessionEnd* desktop_end) {
    const RunOptions options = parse_run_options(argv);
    if (options.help) {
        std::cout << run_usage();
        return 0;
    }
    if (!desktop_end && !link && desktop_play(options)) return run_desktop(argv, options);
    RunPlan plan = plan_run(options, link);
    if (options.record_foxglove)
        plan.after_recording_closed = [content = options.content](const std::filesystem::path& file) {
            const FoxgloveExportResult r = add_foxglove_channels(file, content);
            std::cerr << "cave run: " << file.string() << ": the Foxglove channels added (" << r.device_channels << " streams"
                      << (r.scenario.empty() ? "" : ", the game's") << ")" << std::endl;
        };
    if (plan.session.record && plan.session.record->ring) {
        std::signal(SIGUSR1, on_keep);
        plan.session.record->keep_requested = [] {
            if (!g_keep) return false;
            g_keep = 0;
            return true;
        };
        std::cerr << "cave run: keeping the last " << *options.record_ring << " s in memory; F9, the console's Keep or kill -USR1 " << getpid()
                  << " writes them to " << ring_file(plan.session.record->file, 1).string() << " (then -0002, ...)" << std::endl;
    }
    if (link) write_rank_pid(plan.out_dir, link->rank());
    // The instructor's console listens before the session starts (the page shows it from its
    // first step) and says where, on stdout (stderr with --json, whose stdout is the summary).
    const std::unique_ptr<ConsoleServer> console = start_console(plan);
    if (console) (options.json ? std::cerr : std::cout) << "console: " << console->url() << std::endl;
    Session session(plan.session);
    const auto started_at = std::chrono::system_clock::now();  // the training record's start
    const SessionResult result = session.run();
    end_console(plan);
    if (plan.render_node) {
        if (result.validation_errors > 0) throw RenderError(std::to_string(result.validation_errors) + " Vulkan validation errors");
        return 0;
    }
    const int code = report_run(plan, session, result, options.json, std::cout, started_at);
    if (desktop_end && plan.training) {
        const TrainingGame& game = *plan.training->game;
        using How = DesktopSessionEnd::How;
        desktop_end->how = game.restart_requested() ? How::restart
                           : game.quit_requested()  ? How::quit
                           : game.finished()        ? How::finished
                                                    : How::closed;
        desktop_end->out_dir = plan.out_dir;
    }
    return code;
}

}  // namespace

int cmd_run(const std::vector<std::string>& argv) {
    if (std::find(argv.begin(), argv.end(), "--cluster") == argv.end() || std::find(argv.begin(), argv.end(), "--help") != argv.end() ||
        std::find(argv.begin(), argv.end(), "-h") != argv.end())
        return run_session(argv, nullptr);
    // Every rank runs this with the same options. An error on one rank must end the job,
    // or the others would wait for it in the next collective forever.
    MpiLink link;
    // The session's own error, as opposed to a rank that died: `cave cluster` does not
    // restart a job that left this file (it would fail the same way again).
    const auto give_up = [&](const std::string& message, int code) {
        std::cerr << message << "\n";
        std::error_code ec;
        std::filesystem::create_directories(run_out_dir(argv), ec);
        std::ofstream(run_out_dir(argv) / cluster_error_file) << message << "\n";
        link.abort(code);
    };
    try {
        return run_session(argv, &link);
    } catch (const cli::UsageError& e) {
        // Every rank has the same options, so every rank meets the same usage error: the
        // master says it and ends the job; another rank speaks only if the master did not.
        if (!link.master()) std::this_thread::sleep_for(std::chrono::milliseconds(500));
        give_up(std::string("cave run: ") + e.what() + (link.master() ? "" : " (rank " + std::to_string(link.rank()) + ")"), 2);
    } catch (const std::exception& e) {
        give_up("cave run: rank " + std::to_string(link.rank()) + ": " + e.what(), 1);
    }
    return 1;  // not reached: give_up ends the job
}

}  // namespace cave
