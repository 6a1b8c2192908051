// cave bench cluster: the render cluster against one process, for the main scenario's
// bundled recording at 60 Hz on the Kassel CAVE (3 walls, 4 ranks), the five-sided CAVE
// (5 walls, 6 ranks) and the Kassel CAVE on 2 ranks (a core per rank here) -- frame rate,
// bytes per frame packet, synchronisation (broadcast + swap barrier) -- plus the packet of the residential scenario with 1,000 agents and a PBD
// cloth, and the transport alone (bench cluster-transport: the same broadcasts and barriers
// between ranks that do nothing else). Every job is mpirun on this machine over loopback
// (shared memory); docs/cluster.md says how to read the numbers.
#include <algorithm>
#include <cmath>
#include <fstream>
#include <iostream>
#include <thread>

#include "cave/options/bench_stats.hpp"
#include "cave/cluster/mpi_link.hpp"
#include "cave/core/config.hpp"
#include "cave/display/display_config.hpp"
#include "cave/options/args.hpp"
#include "cave/session/cluster_launcher.hpp"
#include "cave/bench/bench_commands.hpp"
#include "cave/options/content_paths.hpp"

namespace cave {

namespace {

constexpr const char* bench_cluster_usage = R"(usage: cave bench cluster [options]

For each rig (the Kassel CAVE, 3 walls on 4 ranks; the five-sided CAVE, 5 walls on 6
ranks; the Kassel CAVE's 3 walls on 2 ranks, one render node drawing them all -- on a
2-core machine the only case with a core per rank) and each of --runs runs: the main scenario's bundled recording
(residential-pass.mcap) at 60 Hz, every frame drawn, once in one process and once as a
cluster (mpirun --oversubscribe on this machine). Reports the median over the runs of the
frame rate (frames / the master's frame-loop time), the cluster's per-frame packet bytes
and its synchronisation time (the master's broadcast + the swap barrier as the last rank
to reach it sees it), and their ratio to the single process. Then the packet of the
residential scenario with 1,000 walking agents and the PBD cloth banner
(content/bench/residential-crowd.json), and the transport alone: the same packet sizes
broadcast between ranks that do nothing else, each followed by a barrier.

The walls write PNG frames (the headless stand-in for projectors: their encoding competes
for the cores, and on a machine with fewer cores than ranks it delays every rank's next
receive). With a display ($DISPLAY; headless: xvfb-run -a cave bench cluster) the 4- and
6-rank rigs are measured again with --wall-windows, the walls presenting in a window each
as a CAVE's wall nodes do.

options:
  --seconds S    session length per run (default 2)
  --runs N       runs per case (default 3)
  --scale F      output size as a fraction of each display's (default 0.25)
  --out DIR      the runs' folders (default out/bench-cluster)
  --json FILE    write the results as JSON
  -h, --help     this text
)";

constexpr const char* transport_usage = R"(usage: mpirun -np N cave bench cluster-transport [options]

Under mpirun: rank 0 broadcasts --bytes bytes --frames times, every rank meets a barrier
after each broadcast; rank 0 writes the per-frame times to --json FILE as
{"bytes", "ranks", "broadcast_ms", "barrier_ms", "sync_ms"} (each {"median", "p95", "max"}).
)";

Json summary_of(const std::vector<double>& v) { return {{"median", median(v)}, {"p95", percentile(v, 0.95)}, {"max", percentile(v, 1.0)}}; }

Json load_summary(const std::filesystem::path& dir) { return load_json_file(dir / "summary.json").root; }

struct RigCase {
    std::string display;  // content/displays/NAME.json
    unsigned walls, ranks;
};

// The packet target's load: the residential scenario, 1,000 walkers in the street, the cloth.
Json measure_crowd_packet(const std::filesystem::path& content, const std::filesystem::path& out, double seconds) {
    ClusterJob job;
    job.ranks = 2;
    job.oversubscribe = true;
    job.max_restarts = 0;
    job.quiet = true;
    const auto dir = out / "residential-crowd";
    job.run_args = {"--scenario",
                    (content / "bench" / "residential-crowd.json").string(),
                    "--bot",
                    "pass",
                    "--no-records",  // a benchmark's load, no one's training
                    "--banner",
                    "--fps",
                    "60",
                    "--every",
                    "1",
                    "--seconds",
                    std::to_string(seconds),
                    "--size",
                    "384x96",
                    "--out",
                    dir.string()};
    if (run_cluster_job(job).exit_code != 0) throw std::runtime_error("bench cluster: the crowd run failed (see " + dir.string() + ")");
    const Json c = load_summary(dir)["cluster"];
    const Json report = load_json_file(dir / "report.json").root;
    const Json crowd = {{"agents", report["evacuation"]["people"]},
                        {"cloth", true},
                        {"frames", c["frames"]},
                        {"packet_bytes_median", c["packet_bytes"]["median"]},
                        {"packet_bytes_max", c["packet_bytes"]["max"]},
                        {"body_bytes_max", c["body_bytes"]["max"]},
                        {"target_bytes", 256 * 1024}};
    std::printf("  residential + %d agents + cloth: packet %.0f B median, %.0f B max (%.0f B before compression; target <= 262144 B)\n",
                report["evacuation"]["people"].get<int>(), c["packet_bytes"]["median"].get<double>(), c["packet_bytes"]["max"].get<double>(),
                c["body_bytes"]["max"].get<double>());
    return crowd;
}

// The transport alone, at the sizes the sessions sent.
Json measure_transport(const std::filesystem::path& exe, const std::filesystem::path& out, const Json& rigs, const Json& crowd) {
    Json transport = Json::array();
    for (const RigCase& rig : {RigCase{"kassel-cave", 3, 4}, RigCase{"five-sided-cave", 5, 6}}) {
        for (const double bytes : {rigs[rig.walls == 3 ? 0 : 1]["packet_bytes_max"].get<double>(), crowd["packet_bytes_max"].get<double>()}) {
            const auto file = out / ("transport-" + std::to_string(rig.ranks) + "-" + std::to_string(static_cast<long long>(bytes)) + ".json");
            ClusterJob job;
            job.ranks = rig.ranks;
            job.oversubscribe = true;
            std::vector<std::string> command = mpirun_command(job);
            command.insert(command.end(), {exe.string(), "bench", "cluster-transport", "--bytes", std::to_string(static_cast<long long>(bytes)),
                                           "--frames", "600", "--json", file.string()});
            if (run_program(command, true) != 0) throw std::runtime_error("bench cluster: the transport run failed");
            const Json t = load_json_file(file).root;
            std::printf("  transport alone, %u ranks, %lld B: sync %.3f ms median (broadcast %.3f + barrier %.3f), p95 %.3f ms\n", rig.ranks,
                        static_cast<long long>(bytes), t["sync_ms"]["median"].get<double>(), t["broadcast_ms"]["median"].get<double>(),
                        t["barrier_ms"]["median"].get<double>(), t["sync_ms"]["p95"].get<double>());
            transport.push_back(t);
        }
    }
    return transport;
}

}  // namespace

int cmd_bench_cluster_transport(const std::vector<std::string>& argv) {
    const cli::Args args(argv, {{"bytes", "frames", "json"}, {"help"}, 0});
    if (args.flag("help")) {
        std::cout << transport_usage;
        return 0;
    }
    const auto bytes = static_cast<std::size_t>(args.integer_or("bytes", 4096, 0, 1 << 30));
    const auto frames = static_cast<int>(args.integer_or("frames", 600, 1, 1000000));
    MpiLink link;
    std::vector<std::byte> packet(bytes);
    for (std::size_t i = 0; i < bytes; ++i) packet[i] = static_cast<std::byte>((i * 2654435761u) >> 13);
    for (int f = 0; f < frames; ++f) {
        if (link.master()) link.broadcast(packet);
        else link.receive(packet);
        link.swap_barrier();
    }
    const std::vector<double> barrier = link.reduce_min(link.barrier_seconds());
    if (!link.master()) return 0;
    std::vector<double> broadcast_ms, barrier_ms, sync_ms;
    for (int f = 0; f < frames; ++f) {
        broadcast_ms.push_back(link.broadcast_seconds()[static_cast<std::size_t>(f)] * 1e3);
        barrier_ms.push_back(barrier[static_cast<std::size_t>(f)] * 1e3);
        sync_ms.push_back(broadcast_ms.back() + barrier_ms.back());
    }
    const Json out = {{"bytes", bytes},
                      {"ranks", link.size()},
                      {"frames", frames},
                      {"broadcast_ms", summary_of(broadcast_ms)},
                      {"barrier_ms", summary_of(barrier_ms)},
                      {"sync_ms", summary_of(sync_ms)}};
    if (auto file = args.value("json")) std::ofstream(*file) << out.dump(2) << "\n";
    else std::cout << out.dump(2) << "\n";
    return 0;
}

int cmd_bench_cluster(const std::vector<std::string>& argv) {
    const cli::Args args(argv, {{"seconds", "runs", "scale", "out", "json"}, {"help"}, 0});
    if (args.flag("help")) {
        std::cout << bench_cluster_usage;
        return 0;
    }
    const double seconds = args.number_or("seconds", 2.0, 0.1, 600.0);
    const int runs = static_cast<int>(args.integer_or("runs", 3, 1, 100));
    const double scale = args.number_or("scale", 0.25, 0.01, 1.0);
    const std::filesystem::path out = args.value_or("out", "out/bench-cluster");
    const std::filesystem::path content = find_content_dir(std::nullopt);
    const std::filesystem::path exe = self_executable();
    const std::filesystem::path recording = exe.parent_path().parent_path() / "content" / "recordings" / "residential-pass.mcap";
    if (!std::filesystem::exists(recording))
        throw cli::UsageError("bench cluster: no " + recording.string() + " (build the scenario_recordings target)");
    std::filesystem::create_directories(out);

    auto session = [&](const std::filesystem::path& display, const std::filesystem::path& dir) {
        const DisplayConfig d = load_display_config(display);
        const auto width = static_cast<std::uint32_t>(std::max(1.0, std::round(static_cast<double>(d.width) * scale)));
        const auto height = static_cast<std::uint32_t>(std::max(1.0, std::round(static_cast<double>(d.height) * scale)));
        return std::vector<std::string>{"--replay",  recording.string(),
                                        "--display", display.string(),
                                        "--fps",     "60",
                                        "--every",   "1",
                                        "--seconds", std::to_string(seconds),
                                        "--size",    std::to_string(width) + "x" + std::to_string(height),
                                        "--out",     dir.string()};
    };

    std::cout << "cave bench cluster: the main scenario at 60 Hz, " << seconds << " s per run, median of " << runs << " runs, output at " << scale
              << "x the display's size, " << std::thread::hardware_concurrency() << " cores\n";
    // One rig's runs: the single process (headless, PNG frames) and the cluster, whose walls
    // either write PNG frames (a headless stand-in for the projectors, whose encoding
    // competes for the cores) or present in a window each (--wall-windows: what a CAVE's
    // wall nodes do; needs a display).
    auto measure = [&](const RigCase& rig, bool windows) {
        const std::filesystem::path display = content / "displays" / (rig.display + ".json");
        const std::string name = rig.display + "-" + std::to_string(rig.ranks) + "ranks" + (windows ? "-windows" : "");
        std::string wait;
        std::vector<double> single_fps, cluster_fps, packet_median, packet_max, sync_median, sync_p95, broadcast_median, barrier_median;
        for (int run = 0; run < runs; ++run) {
            const auto one_dir = out / (name + "-one");
            std::vector<std::string> single{exe.string(), "run"};
            for (const std::string& a : session(display, one_dir)) single.push_back(a);
            if (run_program(single, true) != 0)
                throw std::runtime_error("bench cluster: the single-process run failed (see " + one_dir.string() + ")");
            const Json s = load_summary(one_dir);
            single_fps.push_back(s["frames"].get<double>() / s["wall_seconds"].get<double>());

            ClusterJob job;
            job.ranks = rig.ranks;
            job.oversubscribe = true;
            job.max_restarts = 0;
            job.quiet = true;
            job.run_args = session(display, out / (name + "-cluster"));
            if (windows) {
                job.run_args.insert(job.run_args.end(), {"--wall-windows", "--no-vsync"});
                job.mpi_args = {"-x", "DISPLAY"};
            }
            if (run_cluster_job(job).exit_code != 0) throw std::runtime_error("bench cluster: the cluster run failed on " + name);
            const Json c = load_summary(out / (name + "-cluster"))["cluster"];
            cluster_fps.push_back(c["frames_per_second"].get<double>());
            packet_median.push_back(c["packet_bytes"]["median"].get<double>());
            packet_max.push_back(c["packet_bytes"]["max"].get<double>());
            sync_median.push_back(c["sync_ms"]["median"].get<double>());
            sync_p95.push_back(c["sync_ms"]["p95"].get<double>());
            broadcast_median.push_back(c["broadcast_ms"]["median"].get<double>());
            barrier_median.push_back(c["barrier_ms"]["median"].get<double>());
            wait = c["wait"].get<std::string>();
        }
        const Json r = {{"display", rig.display},
                        {"walls", rig.walls},
                        {"ranks", rig.ranks},
                        {"walls_output", windows ? "windows" : "png"},
                        {"single_fps", median(single_fps)},
                        {"cluster_fps", median(cluster_fps)},
                        {"fps_ratio", median(cluster_fps) / median(single_fps)},
                        {"packet_bytes_median", median(packet_median)},
                        {"packet_bytes_max", median(packet_max)},
                        {"sync_ms_median", median(sync_median)},
                        {"sync_ms_p95", median(sync_p95)},
                        {"broadcast_ms_median", median(broadcast_median)},
                        {"barrier_ms_median", median(barrier_median)},
                        {"wait", wait},
                        {"runs", {{"single_fps", single_fps}, {"cluster_fps", cluster_fps}, {"sync_ms_median", sync_median}}}};
        std::printf(
            "  %-16s %u walls, %u ranks, walls %-7s: %6.1f fps one process, %6.1f fps cluster (x%.2f); packet %.0f B median, %.0f B max; "
            "sync %.2f ms median (broadcast %.2f + barrier %.2f), p95 %.2f ms; waits %s\n",
            rig.display.c_str(), rig.walls, rig.ranks, windows ? "windows" : "PNG", median(single_fps), median(cluster_fps),
            median(cluster_fps) / median(single_fps), median(packet_median), median(packet_max), median(sync_median), median(broadcast_median),
            median(barrier_median), median(sync_p95), wait.c_str());
        return r;
    };
    // The last PNG case has a core per rank on a 2-core machine (one render node draws the
    // three walls); the others share the cores.
    Json rigs = Json::array();
    for (const RigCase& rig : {RigCase{"kassel-cave", 3, 4}, RigCase{"five-sided-cave", 5, 6}, RigCase{"kassel-cave", 3, 2}})
        rigs.push_back(measure(rig, false));
    Json windowed = Json::array();
    if (std::getenv("DISPLAY")) {
        for (const RigCase& rig : {RigCase{"kassel-cave", 3, 4}, RigCase{"five-sided-cave", 5, 6}}) windowed.push_back(measure(rig, true));
    } else {
        std::printf("  wall windows: skipped (no DISPLAY; run the bench under xvfb-run -a, or on a desktop)\n");
    }

    const Json crowd = measure_crowd_packet(content, out, seconds);
    const Json transport = measure_transport(exe, out, rigs, crowd);
    if (auto file = args.value("json")) {
        const Json all = {{"seconds", seconds},
                          {"runs", runs},
                          {"scale", scale},
                          {"cores", std::thread::hardware_concurrency()},
                          {"rigs", rigs},
                          {"wall_windows", windowed},
                          {"crowd_packet", crowd},
                          {"transport", transport},
                          {"targets", {{"sync_ms", 1.0}, {"packet_bytes", 262144}}}};
        std::ofstream(*file) << all.dump(2) << "\n";
    }
    return 0;
}

}  // namespace cave
