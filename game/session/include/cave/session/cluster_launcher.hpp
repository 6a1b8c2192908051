#pragma once
// `cave cluster`: starts a render cluster job with mpirun and keeps it alive. When a rank
// dies the job ends (MPI's model: a collective cannot go on without a member); the launcher
// starts it again with --resume-frame at the last frame every wall showed
// (OUT/cluster-progress.json), and the master fast-forwards the session -- it replays its
// recording (or re-runs its scripted trainee) to that frame without drawing -- so a session
// resumes within seconds with the state it would have had. A live session (--devices) is
// recorded (OUT/session.mcap unless --record says where); a restart keeps that file as
// NAME.partN.mcap and passes it as --resume-from: the master replays it step for step to
// where it ends, then the live devices go on. docs/cluster.md.
#include <filesystem>
#include <string>
#include <vector>

namespace cave {

// A rank that fails on the session's own error (a bad file or option) leaves its message
// in OUT/cluster-error.txt before it ends the job: that job is not restarted.
inline constexpr const char* cluster_error_file = "cluster-error.txt";

struct ClusterJob {
    std::vector<std::string> run_args;  // `cave run` options (without --cluster)
    unsigned ranks = 4;  // master + 3 walls (the Kassel CAVE)
    unsigned max_restarts = 3;
    std::string mpirun = "mpirun";
    std::vector<std::string> mpi_args;  // extra mpirun options (a hostfile, ...)
    bool oversubscribe = false;  // more ranks than cores (one machine)
    bool quiet = false;  // the job's output to /dev/null (benchmarks)
};

struct ClusterJobResult {
    int exit_code = 0;  // of the last attempt
    unsigned restarts = 0;
    std::vector<std::uint64_t> resumed_at;  // the frame each restart resumed at
    std::filesystem::path out_dir;
};

// `mpirun [--allow-run-as-root as root] [--oversubscribe] MPI_ARGS -np RANKS`: the command
// line every cluster job of this program starts with.
std::vector<std::string> mpirun_command(const ClusterJob& job);

// Runs the job to its end (restarting it as needed). Throws std::runtime_error when mpirun
// cannot be started.
ClusterJobResult run_cluster_job(const ClusterJob& job);

// Runs a program (searched on PATH) to its end: its exit status, or 128 + the signal that
// ended it. `quiet`: its output to /dev/null. Throws std::runtime_error when it cannot start.
int run_program(const std::vector<std::string>& argv, bool quiet);
// This program's path (/proc/self/exe).
std::filesystem::path self_executable();

// The `cave run --out` folder of a run's options (default out/run).
std::filesystem::path run_out_dir(const std::vector<std::string>& run_args);

}  // namespace cave
