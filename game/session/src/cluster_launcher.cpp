#include "cave/session/cluster_launcher.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <optional>
#include <stdexcept>

#include <nlohmann/json.hpp>

extern char** environ;

namespace cave {

std::filesystem::path self_executable() {
    std::error_code ec;
    const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
    if (ec) throw std::runtime_error("cave cluster: cannot find its own program (/proc/self/exe): " + ec.message());
    return exe;
}

namespace {

// The last frame every wall showed, or none (no progress file yet, or an unreadable one).
std::optional<std::uint64_t> read_progress(const std::filesystem::path& file) {
    std::ifstream in(file);
    if (!in) return std::nullopt;
    try {
        const auto j = nlohmann::json::parse(in);
        return j.at("frame").get<std::uint64_t>();
    } catch (const std::exception&) {
        return std::nullopt;
    }
}

}  // namespace

int run_program(const std::vector<std::string>& argv, bool quiet) {
    std::vector<char*> cargv;
    for (const std::string& a : argv) cargv.push_back(const_cast<char*>(a.c_str()));
    cargv.push_back(nullptr);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    if (quiet) {
        posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
        posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, "/dev/null", O_WRONLY, 0);
    }
    pid_t pid = 0;
    const int err = posix_spawnp(&pid, cargv[0], &actions, nullptr, cargv.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    if (err != 0) throw std::runtime_error("cannot start " + argv[0] + ": " + std::strerror(err));
    int status = 0;
    while (waitpid(pid, &status, 0) < 0) {
        if (errno != EINTR) throw std::runtime_error(std::string("waitpid: ") + std::strerror(errno));
    }
    if (WIFEXITED(status)) return WEXITSTATUS(status);
    return 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
}

namespace {
// The last value of a `cave run` option, given as `NAME VALUE` or `NAME=VALUE`.
std::optional<std::string> option_value(const std::vector<std::string>& args, const std::string& name) {
    std::optional<std::string> value;
    for (std::size_t i = 0; i < args.size(); ++i) {
        if (args[i] == name && i + 1 < args.size()) value = args[i + 1];
        else if (args[i].rfind(name + "=", 0) == 0) value = args[i].substr(name.size() + 1);
    }
    return value;
}
}  // namespace

std::filesystem::path run_out_dir(const std::vector<std::string>& run_args) { return option_value(run_args, "--out").value_or("out/run"); }

std::vector<std::string> mpirun_command(const ClusterJob& job) {
    std::vector<std::string> argv{job.mpirun};
    if (geteuid() == 0) argv.push_back("--allow-run-as-root");  // containers and CI run as root
    if (job.oversubscribe) argv.push_back("--oversubscribe");
    argv.insert(argv.end(), job.mpi_args.begin(), job.mpi_args.end());
    argv.insert(argv.end(), {"-np", std::to_string(job.ranks)});
    return argv;
}

namespace {

// The recording as it was when the job died, kept beside the one the restart writes:
// session.mcap -> session.part1.mcap (the next free number; nothing is overwritten).
std::filesystem::path keep_part(const std::filesystem::path& recording) {
    for (unsigned n = 1;; ++n) {
        std::filesystem::path part = recording;
        part.replace_filename(recording.stem().string() + ".part" + std::to_string(n) + recording.extension().string());
        if (std::filesystem::exists(part)) continue;
        std::filesystem::rename(recording, part);  // throws filesystem_error (the launcher's caller reports it)
        return part;
    }
}

}  // namespace

ClusterJobResult run_cluster_job(const ClusterJob& job) {
    ClusterJobResult result;
    result.out_dir = run_out_dir(job.run_args);
    const std::filesystem::path progress = result.out_dir / "cluster-progress.json";
    std::error_code ec;
    std::filesystem::remove(progress, ec);  // an earlier job's progress and error are not this one's
    std::filesystem::remove(result.out_dir / cluster_error_file, ec);
    const std::string exe = self_executable().string();
    std::vector<std::string> run_args = job.run_args;
    // A live session (the trainee's devices on the master) resumes from its own recording:
    // record one if the command does not.
    const bool live = option_value(run_args, "--devices").has_value();
    std::optional<std::filesystem::path> recording;
    if (live) {
        if (auto r = option_value(run_args, "--record")) {
            recording = *r;
        } else {
            recording = result.out_dir / "session.mcap";
            run_args.insert(run_args.end(), {"--record", recording->string()});
            std::cerr << "cave cluster: recording the live session to " << recording->string() << " (what a restart resumes from)\n";
        }
    }
    std::optional<std::uint64_t> resume;
    std::optional<std::filesystem::path> resume_from;
    for (unsigned attempt = 0;; ++attempt) {
        std::vector<std::string> argv = mpirun_command(job);
        argv.insert(argv.end(), {exe, "run", "--cluster"});
        argv.insert(argv.end(), run_args.begin(), run_args.end());
        if (resume) argv.insert(argv.end(), {"--resume-frame", std::to_string(*resume)});
        if (resume_from) argv.insert(argv.end(), {"--resume-from", resume_from->string()});
        try {
            result.exit_code = run_program(argv, job.quiet);
        } catch (const std::runtime_error& e) {
            throw std::runtime_error(std::string("cave cluster: ") + e.what() + " (Open MPI's mpirun: tools/setup installs openmpi-bin)");
        }
        if (result.exit_code == 0) return result;
        // The session's own error (a bad file, bad options) would fail the same way again.
        // Anything else -- a rank killed by a signal, a machine gone, mpirun tearing the
        // job down (whatever exit status it reports) -- is worth a restart.
        const std::optional<std::uint64_t> shown = read_progress(progress);
        if (std::filesystem::exists(result.out_dir / cluster_error_file)) {
            std::cerr << "cave cluster: the job failed on its own error (exit status " << result.exit_code << ", "
                      << (result.out_dir / cluster_error_file).string() << "); not restarting it\n";
            return result;
        }
        if (attempt >= job.max_restarts) {
            std::cerr << "cave cluster: the job ended (exit status " << result.exit_code << ") after " << job.max_restarts
                      << " restarts; giving up\n";
            return result;
        }
        // Every wall showed `shown`; a node may have died before writing its image of it,
        // so that frame is drawn again.
        resume = shown.value_or(0);
        if (live) {
            // Replayed up to where it goes (the master may resume earlier than `shown` when
            // the last chunk did not reach the disk); none yet: the session starts again.
            resume_from.reset();
            if (std::filesystem::exists(*recording)) resume_from = keep_part(*recording);
            else resume = 0;
        }
        result.resumed_at.push_back(*resume);
        ++result.restarts;
        std::cerr << "cave cluster: the job ended (exit status " << result.exit_code << ": a rank died?); restarting it at frame " << *resume;
        if (resume_from) std::cerr << ", its live input replayed from " << resume_from->string();
        std::cerr << " (restart " << result.restarts << " of at most " << job.max_restarts << ")\n";
    }
}

}  // namespace cave
