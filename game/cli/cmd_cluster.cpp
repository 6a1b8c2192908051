// `cave cluster`: a render cluster job that survives a rank's death (cluster_launcher.hpp).
#include <algorithm>
#include <iostream>
#include <sstream>

#include "cave/options/args.hpp"
#include "cave/session/cluster_launcher.hpp"
#include "commands.hpp"

namespace cave {

namespace {
constexpr const char* cluster_usage = R"(usage: cave cluster [options] -- run [cave run options]

Runs `cave run --cluster` under mpirun: rank 0 is the master (devices, simulation, sound,
recording), ranks 1..N-1 draw the display's screens (a screen's "node", else round-robin).
When a rank dies the job ends (MPI's model); the launcher starts it again with
--resume-frame at the last frame every wall showed (OUT/cluster-progress.json) and the
master fast-forwards the session to it, so it goes on with the same state. A live session
(--devices) is recorded (to OUT/session.mcap unless --record says where); a restart keeps
that file as NAME.partN.mcap and the master replays it step for step as far as it goes
(at most the last chunk written before the death is missing: the resume frame is then
earlier), then the live devices take over. A job that ends on the session's own error (a
bad file or option: OUT/cluster-error.txt) is not restarted.

options:
  --np N             ranks, the master included (default 4: the Kassel CAVE's 3 walls)
  --restarts N       give up after N restarts (default 3)
  --mpirun PATH      the MPI launcher (default: mpirun)
  --mpi-args ARGS    more mpirun options, split at spaces (e.g. "--hostfile walls.txt")
  --oversubscribe    allow more ranks than cores (one machine: tests and benchmarks)
  -h, --help         this text

example:
  cave cluster --np 4 --oversubscribe -- run --scenario residential --bot pass --out out/cluster
)";
}  // namespace

int cmd_cluster(const std::vector<std::string>& argv) {
    const auto split = std::find(argv.begin(), argv.end(), "--");
    const bool help = std::find(argv.begin(), split, "--help") != split || std::find(argv.begin(), split, "-h") != split;
    if (help) {
        std::cout << cluster_usage;
        return 0;
    }
    if (split == argv.end() || split + 1 == argv.end() || *(split + 1) != "run")
        throw cli::UsageError("give the session after --: cave cluster [options] -- run [cave run options]");
    const cli::Args args(std::vector<std::string>(argv.begin(), split), {{"np", "restarts", "mpirun", "mpi-args"}, {"help", "oversubscribe"}, 0});
    ClusterJob job;
    job.run_args.assign(split + 2, argv.end());
    for (const std::string& a : job.run_args)
        if (a == "--cluster" || a == "--resume-frame" || a == "--resume-from" || a == "--window")
            throw cli::UsageError("cave cluster adds --cluster, --resume-frame and --resume-from itself, and runs headless: leave out " + a);
    job.ranks = static_cast<unsigned>(args.integer_or("np", 4, 1, 4096));
    job.max_restarts = static_cast<unsigned>(args.integer_or("restarts", 3, 0, 1000));
    job.mpirun = args.value_or("mpirun", "mpirun");
    job.oversubscribe = args.flag("oversubscribe");
    if (auto extra = args.value("mpi-args")) {
        std::stringstream in(*extra);
        for (std::string a; in >> a;) job.mpi_args.push_back(a);
    }
    const ClusterJobResult r = run_cluster_job(job);
    if (r.restarts > 0) {
        std::cerr << "cave cluster: " << r.restarts << " restart(s), resumed at frame";
        for (std::uint64_t f : r.resumed_at) std::cerr << " " << f;
        std::cerr << "\n";
    }
    return r.exit_code;
}

}  // namespace cave
