// cave bench pbd: the paper's Table 1 -- its three scenes, 16 iterations at 10 ms, timed
// per frame for the serial reference and the colour-parallel solver on 1 and 2 threads,
// beside the paper's numbers (2012 laptop: i7 4 cores, GeForce 610M).
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <optional>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>

#include "cave/core/config.hpp"
#include "cave/physics/paper_scenes.hpp"
#include "cave/physics_gpu/vulkan_pbd.hpp"
#include "cave/options/args.hpp"
#include "cave/bench/bench_commands.hpp"

namespace cave {

namespace {

constexpr const char* bench_pbd_usage = R"(usage: cave bench pbd [options]

Runs the three scenes of Fratarcangeli & Pellacini's Table 1 (generated to its counts) for
--frames frames each and prints, per scene, the particles, constraints and colours per
type (smallest-last; first-fit in input order beside it), and the median and mean ms per
frame of the serial reference, the colour-parallel solver on 1 thread with its scalar
kernels, and on 1 and 2 threads with the --simd kernels, with the paper's times and our
speed-up over them; then the independent particle groups and the sync points per frame
on 2 threads beside what one phase per colour would need (the paper's scheme).

options:
  --frames N     frames per solver and scene (default 500)
  --scene N      only scene 0, 1 or 2
  --simd KIND    auto (default: AVX2 when the processor has it), scalar or avx2
  --gpu NAME     the Vulkan device for the compute solver's column (default: CAVE_GPU,
                 else a discrete GPU, else an integrated one, else lavapipe)
  --no-vulkan    leave the Vulkan compute column out
  --busy-core    also time the 2-thread solver while another process spins on one core
                 (the issue's graceful-degradation check: scene 1 within 3x of idle)
  --json FILE    also write the results as JSON
  -h, --help     this text
)";

double ms_since(std::chrono::steady_clock::time_point t) {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t).count();
}

struct Timing {
    double mean = 0, median = 0;
    double sync_points = 0;  // per frame
};

Timing time_frames(int scene, PbdSolver solver, unsigned threads, int frames, PbdSimd simd) {
    PbdSystem s = make_paper_scene(scene);
    s.settings.simd = simd;
    s.finalize();
    JobSystem jobs(threads);
    std::vector<double> ms;
    ms.reserve(static_cast<std::size_t>(frames));
    for (int f = 0; f < frames; ++f) {
        const auto t = std::chrono::steady_clock::now();
        s.step(solver, &jobs);
        ms.push_back(ms_since(t));
    }
    Timing r;
    r.sync_points = static_cast<double>(s.stats().sync_points) / frames;
    for (double v : ms) r.mean += v / frames;
    std::sort(ms.begin(), ms.end());
    r.median = ms[ms.size() / 2];
    return r;
}

// The compute solver: each frame submitted and waited for (the CPU columns' meaning too).
Timing time_vulkan_frames(GpuContext& gpu, int scene, int frames) {
    PbdSystem s = make_paper_scene(scene);
    s.finalize();
    VulkanPbdSolver solver(gpu, s);
    solver.step();  // warm-up: first submissions compile pipelines lazily on some drivers
    std::vector<double> ms;
    for (int f = 0; f < frames; ++f) {
        const auto t = std::chrono::steady_clock::now();
        solver.step();
        ms.push_back(ms_since(t));
    }
    Timing r;
    r.sync_points = solver.dispatches_per_step();
    for (double v : ms) r.mean += v / frames;
    std::sort(ms.begin(), ms.end());
    r.median = ms[ms.size() / 2];
    return r;
}

}  // namespace

int cmd_bench_pbd(const std::vector<std::string>& argv) {
    const cli::Args args(argv, {{"frames", "scene", "json", "simd", "gpu"}, {"help", "busy-core", "no-vulkan"}, 0});
    if (args.flag("help")) {
        std::cout << bench_pbd_usage;
        return 0;
    }
    const int frames = static_cast<int>(args.integer_or("frames", 500, 1, 100000));
    const int only = static_cast<int>(args.integer_or("scene", -1, 0, 2));
    const std::string simd_name = args.value("simd").value_or("auto");
    PbdSimd simd = PbdSimd::automatic;
    if (simd_name == "scalar") simd = PbdSimd::scalar;
    else if (simd_name == "avx2") simd = PbdSimd::avx2;
    else if (simd_name != "auto") throw cli::UsageError("--simd: auto, scalar or avx2, not '" + simd_name + "'");
    PbdSystem probe;
    probe.settings.simd = simd;
    const std::string kernels = probe.simd_in_use();
    std::unique_ptr<GpuContext> gpu;
    std::string gpu_note = "left out (--no-vulkan)";
    if (!args.flag("no-vulkan")) {
        try {
            GpuOptions options;
            options.gpu_name = args.value("gpu").value_or("");
            gpu = std::make_unique<GpuContext>(options);
            gpu_note = gpu->device_name();
        } catch (const std::exception& e) {
            gpu_note = std::string("no Vulkan device: ") + e.what();
        }
    }
    Json report = {{"scenes", Json::array()}, {"vulkan_device", gpu_note}};
    std::printf("cave bench pbd: %d frames, dt 10 ms, 16 iterations (ms per frame: median / mean), kernels: %s, vulkan: %s\n", frames,
                kernels.c_str(), gpu_note.c_str());
    std::printf("%-7s %9s  %-26s %-13s %-15s %-15s %-15s %-15s %-17s %-22s %s\n", "scene", "particles", "constraints/colours (first-fit)",
                "colouring ms", "serial", "1 thr scalar", "cpu 1 thread", "cpu 2 threads", "vulkan", "paper cpu1/cpuN/gpu",
                "speed-up vs paper cpu1, cpuN, gpu");
    for (int scene = 0; scene < 3; ++scene) {
        if (only >= 0 && scene != only) continue;
        PbdSystem s = make_paper_scene(scene);
        PbdSystem first_fit = make_paper_scene(scene);
        first_fit.finalize(ColouringOrder::input);
        const auto t = std::chrono::steady_clock::now();
        s.finalize(ColouringOrder::smallest_last);
        const double colouring_ms = ms_since(t);
        Json constraints = Json::object(), colours = Json::object(), colours_ff = Json::object();
        std::string text;
        const auto type = [&](const char* name, std::size_t n, std::uint32_t c, std::uint32_t ff) {
            if (n == 0) return;
            constraints[name] = n;
            colours[name] = c;
            colours_ff[name] = ff;
            text +=
                std::string(text.empty() ? "" : " ") + name[0] + ":" + std::to_string(n) + "/" + std::to_string(c) + "(" + std::to_string(ff) + ")";
        };
        type("stretch", s.stretch.size(), s.colours(s.stretch.colour_start), first_fit.colours(first_fit.stretch.colour_start));
        type("bending", s.bending.size(), s.colours(s.bending.colour_start), first_fit.colours(first_fit.bending.colour_start));
        type("tetrahedral", s.volume.size(), s.colours(s.volume.colour_start), first_fit.colours(first_fit.volume.colour_start));
        const Timing serial = time_frames(scene, PbdSolver::serial, 1, frames, simd);
        const Timing scalar1 = time_frames(scene, PbdSolver::colour_parallel, 1, frames, PbdSimd::scalar);
        const Timing cpu1 = time_frames(scene, PbdSolver::colour_parallel, 1, frames, simd);
        const Timing cpu2 = time_frames(scene, PbdSolver::colour_parallel, 2, frames, simd);
        // One phase per colour and one for the collisions, every iteration: the paper's scheme.
        const double colour_phases =
            static_cast<double>(s.settings.iterations) * (s.colours(s.stretch.colour_start) + s.colours(s.bending.colour_start) +
                                                          s.colours(s.volume.colour_start) + (s.colliders.empty() ? 0 : 1));
        std::optional<Timing> vulkan;
        if (gpu) vulkan = time_vulkan_frames(*gpu, scene, frames);
        std::optional<Timing> busy;
        if (args.flag("busy-core")) {
            // A competing process: one busy loop, as a compile or a browser would be.
            const pid_t child = fork();
            if (child == 0) {
                volatile unsigned long k = 0;
                for (;;) {
                    k = k + 1;  // a volatile store per turn: the loop cannot be optimised away
                }
            }
            busy = time_frames(scene, PbdSolver::colour_parallel, 2, frames, simd);
            kill(child, SIGKILL);
            waitpid(child, nullptr, 0);
        }
        const PaperTimes paper = paper_times(scene);
        char vulkan_text[32] = "       -        ";
        if (vulkan) std::snprintf(vulkan_text, sizeof vulkan_text, "%7.2f / %7.2f", vulkan->median, vulkan->mean);
        char gpu_ratio[16] = "-";
        if (vulkan) std::snprintf(gpu_ratio, sizeof gpu_ratio, "%.2fx", paper.gpu / vulkan->median);
        std::printf(
            "scene%-2d %9zu  %-26s %-13.1f %6.2f / %6.2f %6.2f / %6.2f %6.2f / %6.2f %6.2f / %6.2f %-17s %6.1f / %5.1f / %4.1f   %5.1fx, %5.1fx, "
            "%s\n",
            scene, s.particles.size(), text.c_str(), colouring_ms, serial.median, serial.mean, scalar1.median, scalar1.mean, cpu1.median, cpu1.mean,
            cpu2.median, cpu2.mean, vulkan_text, paper.cpu_single, paper.cpu_multi, paper.gpu, paper.cpu_single / cpu1.median,
            paper.cpu_multi / cpu2.median, gpu_ratio);
        std::printf("        %zu independent particle groups, %zu slabs; sync points per frame on 2 threads: %.0f (one phase per colour: %.0f)%s\n",
                    s.independent_groups(), s.slabs(), cpu2.sync_points, colour_phases,
                    vulkan ? (", vulkan dispatches per frame: " + std::to_string(static_cast<int>(vulkan->sync_points))).c_str() : "");
        if (busy)
            std::printf("        with a busy process on one core: cpu 2 threads %.2f / %.2f ms (%.1fx its idle median)\n", busy->median, busy->mean,
                        busy->median / cpu2.median);
        report["scenes"].push_back({{"name", "scene" + std::to_string(scene)},
                                    {"particles", s.particles.size()},
                                    {"iterations", s.settings.iterations},
                                    {"dt", s.settings.dt},
                                    {"frames", frames},
                                    {"constraints", constraints},
                                    {"colours", colours},
                                    {"colours_first_fit", colours_ff},
                                    {"colouring_ms", colouring_ms},
                                    {"kernels", kernels},
                                    {"independent_groups", s.independent_groups()},
                                    {"slabs", s.slabs()},
                                    {"sync_points_per_frame",
                                     {{"cpu_2", cpu2.sync_points},
                                      {"one_phase_per_colour", colour_phases},
                                      {"vulkan_dispatches", vulkan ? Json(vulkan->sync_points) : Json(nullptr)}}},
                                    {"median_ms",
                                     {{"serial", serial.median},
                                      {"cpu_1_scalar", scalar1.median},
                                      {"cpu_1", cpu1.median},
                                      {"cpu_2", cpu2.median},
                                      {"vulkan", vulkan ? Json(vulkan->median) : Json(nullptr)},
                                      {"cpu_2_busy_core", busy ? Json(busy->median) : Json(nullptr)}}},
                                    {"mean_ms",
                                     {{"serial", serial.mean},
                                      {"cpu_1_scalar", scalar1.mean},
                                      {"cpu_1", cpu1.mean},
                                      {"cpu_2", cpu2.mean},
                                      {"vulkan", vulkan ? Json(vulkan->mean) : Json(nullptr)}}},
                                    {"paper_ms", {{"cpu_single", paper.cpu_single}, {"cpu_multi", paper.cpu_multi}, {"gpu", paper.gpu}}}});
    }
    if (auto file = args.value("json")) {
        std::ofstream out(*file);
        out << report.dump(2) << "\n";
        if (!out) throw std::runtime_error(*file + ": cannot write");
    }
    return 0;
}

}  // namespace cave
