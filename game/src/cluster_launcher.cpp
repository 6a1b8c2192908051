#include "cluster_launcher.hpp"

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

std::filesystem::path run_out_dir(const std::vector<std::string>& run_args) {
    std::filesystem::path out = "out/run";
    for (std::size_t i = 0; i + 1 < run_args.size(); ++i)
        if (run_args[i] == "--out") out = run_args[i + 1];
    for (const std::string& a : run_args)
        if (a.rfind("--out=", 0) == 0) out = a.substr(6);
    return out;
}

std::vector<std::string> mpirun_command(const ClusterJob& job) {
    std::vector<std::string> argv{job.mpirun};
    if (geteuid() == 0) argv.push_back("--allow-run-as-root");  // containers and CI run as root
    if (job.oversubscribe) argv.push_back("--oversubscribe");
    argv.insert(argv.end(), job.mpi_args.begin(), job.mpi_args.end());
    argv.insert(argv.end(), {"-np", std::to_string(job.ranks)});
    return argv;
}

ClusterJobResult run_cluster_job(const ClusterJob& job) {
    ClusterJobResult result;
    result.out_dir = run_out_dir(job.run_args);
    const std::filesystem::path progress = result.out_dir / "cluster-progress.json";
    std::error_code ec;
    std::filesystem::remove(progress, ec);  // an earlier job's progress and error are not this one's
    std::filesystem::remove(result.out_dir / cluster_error_file, ec);
    const std::string exe = self_executable().string();
    std::optional<std::uint64_t> resume;
    for (unsigned attempt = 0;; ++attempt) {
        std::vector<std::string> argv = mpirun_command(job);
        argv.insert(argv.end(), {exe, "run", "--cluster"});
        argv.insert(argv.end(), job.run_args.begin(), job.run_args.end());
        if (resume) argv.insert(argv.end(), {"--resume-frame", std::to_string(*resume)});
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
        if (std::find(job.run_args.begin(), job.run_args.end(), "--devices") != job.run_args.end()) {
            // Its input was the trainee's, live: there is nothing to fast-forward through yet
            // (docs/cluster.md, "What resume does not cover yet").
            std::cerr << "cave cluster: the job ended (exit status " << result.exit_code
                      << "); a live session (--devices) cannot be resumed yet, so it is not restarted\n";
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
        result.resumed_at.push_back(*resume);
        ++result.restarts;
        std::cerr << "cave cluster: the job ended (exit status " << result.exit_code << ": a rank died?); restarting it at frame " << *resume
                  << " (restart " << result.restarts << " of at most " << job.max_restarts << ")\n";
    }
}

}  // namespace cave
