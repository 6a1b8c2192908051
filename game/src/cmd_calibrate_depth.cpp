// cave calibrate-depth: fills Avetisyan et al.'s depth lookup table from a tracked
// checkerboard -- simulated (the engine renders the board for the synthetic Kinect) or
// from recorded observations -- and reports what the table does to held-out boards.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>

#include "cli.hpp"
#include "commands.hpp"
#include "depth_calibration.hpp"
#include "render_options.hpp"

namespace cave {

namespace {

constexpr const char* calibrate_depth_usage = R"(usage: cave calibrate-depth (--simulate | --observations FILE) --out TABLE
                            [--poses N] [--seed N] [--report FILE] [--coverage DIR]
                            [--save-observations FILE] [--gpu NAME]

Fills the per-pixel, per-depth lookup table of Avetisyan et al. ("Calibration of Depth
Camera Arrays", eqs. 1-8): a checkerboard whose centre and rotation a 6-DOF tracker
reports is swept through the depth camera's view; each inner corner's true distance
(eqs. 1-7) is paired with what the camera measured at the corner's pixel (eq. 8). The
table is stored sub-sampled (16-pixel nodes, 50 mm bins, 0.4-6 m) and interpolated where
no observation reached.

modes:
  --simulate           the paper's Kinect mount looking into the CAVE; the engine renders a
                       9 x 7 board of 8 cm squares at N poses over 1.0-3.2 m for the
                       synthetic Kinect (its Table-1-shaped error, noise, quantisation)
  --observations FILE  recorded pairs, CSV lines u,v,measured_mm,true_distance_m (a live
                       sweep with a tracker writes these; so does --save-observations)

options:
  --out TABLE          the table (binary, CAVEDLT2); cave depth-sim --correction reads it
  --poses N            simulated board poses (default 400)
  --seed N             the simulated sweep's seed (default 1)
  --intrinsics LIST    fx,fy,cx,cy of the depth camera (default 525,525,319.5,239.5)
  --report FILE        JSON: observations, coverage, and (simulated) the mean absolute error
                       of held-out boards before and after the table
  --coverage DIR       coverage pictures while the sweep goes on (every 10 %) and at the end:
                       per table node the share of depth bins reached (left), per depth bin
                       the share of nodes (right) -- what is still uncovered
  --save-observations FILE  the observations as CSV
  --gpu NAME           the Vulkan device for --simulate
  -h, --help           this text
)";

}  // namespace

int cmd_calibrate_depth(const std::vector<std::string>& argv) {
    const cli::Args args(argv, {{"observations", "out", "poses", "seed", "intrinsics", "report", "coverage", "save-observations", "gpu"},
                                {"help", "simulate", "validation"}, 0});
    if (args.flag("help")) {
        std::cout << calibrate_depth_usage;
        return 0;
    }
    const bool simulate = args.flag("simulate");
    const auto recorded = args.value("observations");
    if (simulate == recorded.has_value()) throw cli::UsageError("give exactly one of --simulate and --observations FILE");
    const auto out = args.value("out");
    if (!out) throw cli::UsageError("--out TABLE is required");

    SimulatedSweep sweep;
    sweep.poses = static_cast<std::uint32_t>(args.integer_or("poses", 400, 1, 100000));
    sweep.seed = static_cast<std::uint64_t>(args.integer_or("seed", 1, 0, 1ll << 62));
    if (const auto k = args.number_list("intrinsics", -1e6, 1e6)) {
        if (k->size() != 4 || !((*k)[0] > 0) || !((*k)[1] > 0)) throw cli::UsageError("--intrinsics expects fx,fy,cx,cy with positive focal lengths");
        sweep.intrinsics = {static_cast<float>((*k)[0]), static_cast<float>((*k)[1]), static_cast<float>((*k)[2]), static_cast<float>((*k)[3])};
    }
    const auto coverage_dir = args.value("coverage");
    if (coverage_dir) std::filesystem::create_directories(*coverage_dir);
    const float near_mm = 1000.0f * sweep.volume.near_m * 0.8f, far_mm = 1000.0f * sweep.volume.far_m * 1.3f;

    DepthCorrectionTable table(CorrectionTableLayout{}, sweep.intrinsics);
    std::vector<DepthObservation> observations;
    const auto t0 = std::chrono::steady_clock::now();
    std::uint64_t validation_errors = 0;
    try {
        if (simulate) {
            GpuContext gpu(gpu_options(args));
            std::uint32_t next_tenth = 1;
            observations = rendered_sweep(gpu, sweep, [&](std::uint32_t done, std::uint32_t total) {
                if (done * 10 < next_tenth * total) return;
                next_tenth = done * 10 / total + 1;
                std::fprintf(stderr, "cave calibrate-depth: %u/%u board poses\n", done, total);
            });
            validation_errors = gpu.validation_errors();
        } else {
            observations = load_observations_csv(*recorded);
        }
    } catch (const std::runtime_error& e) {
        std::cerr << "cave calibrate-depth: " << e.what() << "\n";
        return 1;
    }
    // Coverage as it grew: the table after each tenth of the observations.
    if (coverage_dir) {
        DepthCorrectionTable growing(CorrectionTableLayout{}, sweep.intrinsics);
        for (int tenth = 1; tenth <= 10; ++tenth) {
            const std::size_t from = observations.size() * static_cast<std::size_t>(tenth - 1) / 10, to = observations.size() * static_cast<std::size_t>(tenth) / 10;
            growing.add(std::span<const DepthObservation>(observations.data() + from, to - from));
            char name[32];
            std::snprintf(name, sizeof name, "coverage-%03d.png", tenth * 10);
            write_png(std::filesystem::path(*coverage_dir) / name, coverage_picture(growing, near_mm, far_mm));
        }
    }
    table.add(observations);
    table.finish();
    try {
        table.save(*out);
        if (auto csv = args.value("save-observations")) save_observations_csv(*csv, observations);
    } catch (const std::runtime_error& e) {
        std::cerr << "cave calibrate-depth: " << e.what() << "\n";
        return 1;
    }
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const CorrectionCoverage c = table.coverage();
    Json report = {{"observations", observations.size()},
                   {"cells", c.cells},
                   {"cells_observed", c.observed},
                   {"coverage", c.fraction()},
                   {"table", {{"nodes", {table.nodes_x(), table.nodes_y()}}, {"cell_px", table.layout().cell_px}, {"bins", table.bins()},
                              {"bin_mm", table.layout().bin_mm}, {"range_mm", {table.layout().min_mm, table.layout().max_mm}},
                              {"file_bytes", std::filesystem::file_size(*out)}}},
                   {"seconds", seconds}};
    std::printf("cave calibrate-depth: %zu observations, %.1f %% of %u table cells observed -> %s\n", observations.size(), 100.0 * c.fraction(), c.cells,
                out->c_str());
    if (simulate) {
        report["poses"] = sweep.poses;
        auto held_out = [&](const DepthCorrectionTable& t, const DepthSensorModel& model, std::uint64_t seed) {
            return held_out_error(t, sweep.board, sweep.camera, sweep.intrinsics, sweep.volume, model, seed);
        };
        DepthSensorModel clean = sweep.sensor;
        clean.noise_scale = 0.0f, clean.quantise = false;
        const HeldOutError systematic = held_out(table, clean, sweep.seed + 1000);
        const HeldOutError noisy = held_out(table, sweep.sensor, sweep.seed + 2000);
        // What the table's resolution costs: a table filled from noise-free observations.
        DepthCorrectionTable ideal(CorrectionTableLayout{}, sweep.intrinsics);
        {
            const TrackerToCamera extrinsics = tracker_to_camera(sweep.camera);
            Pcg32 rng = Pcg32::from_seed(sweep.seed + 3000);
            for (const TrackedBoardPose& pose : sweep_board_poses(sweep.poses * 4, sweep.seed + 3000, sweep.board, sweep.camera, sweep.intrinsics, 640, 480, sweep.volume))
                ideal.add(simulate_corner_observations(sweep.board, pose, extrinsics, sweep.intrinsics, 640, 480, clean, rng));
            ideal.finish();
        }
        const HeldOutError resolution = held_out(ideal, clean, sweep.seed + 1000);
        report["held_out"] = {{"corners", systematic.corners},
                              {"systematic_mae_mm", {{"before", systematic.raw_mae_mm}, {"after", systematic.corrected_mae_mm}}},
                              {"with_noise_mae_mm", {{"before", noisy.raw_mae_mm}, {"after", noisy.corrected_mae_mm}}},
                              {"resolution_cost_mae_mm", resolution.corrected_mae_mm}};
        std::printf("held-out boards (%zu corners): systematic error %.1f -> %.1f mm mean absolute; with the sensor's noise %.1f -> %.1f mm;\n"
                    "the table's resolution alone (noise-free sweep, 4x the poses) leaves %.1f mm\n",
                    systematic.corners, systematic.raw_mae_mm, systematic.corrected_mae_mm, noisy.raw_mae_mm, noisy.corrected_mae_mm, resolution.corrected_mae_mm);
    }
    if (auto r = args.value("report")) {
        std::ofstream f(*r);
        f << report.dump(2) << "\n";
        if (!f) {
            std::cerr << "cave calibrate-depth: " << *r << ": cannot write\n";
            return 1;
        }
    }
    return validation_errors ? 1 : 0;
}

}  // namespace cave
