// cave calibrate-depth: fills Avetisyan et al.'s depth lookup table from a tracked
// checkerboard -- simulated (the engine renders the board for the synthetic Kinect) or
// from recorded observations -- and reports what the table does to held-out boards.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>

#include "cave/sim_devices/board_sweep_session.hpp"
#include "cave/options/args.hpp"
#include "cave/options/content_paths.hpp"
#include "cave/session/device_catalog.hpp"
#include "cave/tools/tool_commands.hpp"
#include "cave/sim_devices/depth_calibration.hpp"
#include "cave/options/render_options.hpp"

namespace cave {

namespace {

constexpr const char* calibrate_depth_usage = R"(usage: cave calibrate-depth (--simulate | --recording FILE | --observations FILE) --out TABLE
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
  --recording FILE     a session recorded with the camera and a 6-DOF tracker of the board
                       (cave record --devices kinect.0,board.0; --simulate makes one): each
                       frame taken while the tracker saw the board stand still is paired
                       with its pose; every 5th pose the board stood still in is held out
                       to test the table on
  --observations FILE  recorded pairs, CSV lines u,v,measured_mm,true_distance_m (as
                       --save-observations writes them)

options for --recording:
  --camera ID          the depth camera (default kinect.0; its pose from its config,
                       content/devices/kinect.json or kinect-N.json)
  --tracker ID         the board's tracker (default board.0: its pose stream)
  --board CxR          the board's inner corners (default 9x7)
  --square M           its squares' edge in metres (default 0.08)
  --content DIR        the content folder with devices/*.json (default: found as for run)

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

// --recording's options: which streams are the camera and the tracker, and the board.
RecordedSweepOptions recorded_sweep_options(const cli::Args& args) {
    RecordedSweepOptions o;
    o.camera = args.value_or("camera", "kinect.0");
    o.tracker = args.value_or("tracker", "board.0");
    if (!is_depth_camera(o.camera)) throw cli::UsageError("--camera expects kinect.0 or kinect.1, got '" + o.camera + "'");
    if (auto b = args.value("board")) {
        const auto [columns, rows] = parse_size(*b);
        if (columns < 2 || rows < 2 || columns > 100 || rows > 100) throw cli::UsageError("--board expects CxR inner corners, 2 to 100 each");
        o.board.w = columns, o.board.h = rows;
    }
    o.board.alpha_m = static_cast<float>(args.number_or("square", o.board.alpha_m, 0.001, 1.0));
    if (args.value("intrinsics")) throw cli::UsageError("--intrinsics: a recording's frames carry the camera's own");
    return o;
}

// Coverage as it grew: the table after each tenth of the observations.
void write_coverage_pictures(const std::filesystem::path& dir, const std::vector<DepthObservation>& observations, const DepthIntrinsics& intrinsics,
                             float near_mm, float far_mm) {
    DepthCorrectionTable growing(CorrectionTableLayout{}, intrinsics);
    for (int tenth = 1; tenth <= 10; ++tenth) {
        const std::size_t from = observations.size() * static_cast<std::size_t>(tenth - 1) / 10,
                          to = observations.size() * static_cast<std::size_t>(tenth) / 10;
        growing.add(std::span<const DepthObservation>(observations.data() + from, to - from));
        char name[32];
        std::snprintf(name, sizeof name, "coverage-%03d.png", tenth * 10);
        write_png(dir / name, coverage_picture(growing, near_mm, far_mm));
    }
}

// The simulated sweep's table on boards it never saw: its systematic error, with the
// sensor's noise, and what the table's resolution alone leaves (a noise-free sweep).
Json simulated_held_out(const SimulatedSweep& sweep, const DepthCorrectionTable& table) {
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
        for (const TrackedBoardPose& pose :
             sweep_board_poses(sweep.poses * 4, sweep.seed + 3000, sweep.board, sweep.camera, sweep.intrinsics, 640, 480, sweep.volume))
            ideal.add(simulate_corner_observations(sweep.board, pose, extrinsics, sweep.intrinsics, 640, 480, clean, rng));
        ideal.finish();
    }
    const HeldOutError resolution = held_out(ideal, clean, sweep.seed + 1000);
    const Json j = {{"corners", systematic.corners},
                    {"systematic_mae_mm", {{"before", systematic.raw_mae_mm}, {"after", systematic.corrected_mae_mm}}},
                    {"with_noise_mae_mm", {{"before", noisy.raw_mae_mm}, {"after", noisy.corrected_mae_mm}}},
                    {"resolution_cost_mae_mm", resolution.corrected_mae_mm}};
    std::printf(
        "held-out boards (%zu corners): systematic error %.1f -> %.1f mm mean absolute; with the sensor's noise %.1f -> %.1f mm;\n"
        "the table's resolution alone (noise-free sweep, 4x the poses) leaves %.1f mm\n",
        systematic.corners, systematic.raw_mae_mm, systematic.corrected_mae_mm, noisy.raw_mae_mm, noisy.corrected_mae_mm,
        resolution.corrected_mae_mm);
    return j;
}

}  // namespace

int cmd_calibrate_depth(const std::vector<std::string>& argv) {
    const cli::Args args(argv, {{"observations", "recording", "camera", "tracker", "board", "square", "content", "out", "poses", "seed", "intrinsics",
                                 "report", "coverage", "save-observations", "gpu"},
                                {"help", "simulate", "validation"},
                                0});
    if (args.flag("help")) {
        std::cout << calibrate_depth_usage;
        return 0;
    }
    const bool simulate = args.flag("simulate");
    const auto recorded = args.value("observations");
    const auto recording = args.value("recording");
    if (int{simulate} + int{recorded.has_value()} + int{recording.has_value()} != 1)
        throw cli::UsageError("give exactly one of --simulate, --recording FILE and --observations FILE");
    RecordedSweepOptions from_recording;
    if (recording) {
        from_recording = recorded_sweep_options(args);
    } else if (args.value("camera") || args.value("tracker") || args.value("board") || args.value("square")) {
        throw cli::UsageError("--camera, --tracker, --board and --square are for --recording");
    }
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

    std::vector<DepthObservation> observations;
    RecordedSweep sweep_recorded;
    const auto t0 = std::chrono::steady_clock::now();
    std::uint64_t validation_errors = 0;
    try {
        if (recording) {
            const std::filesystem::path content = find_content_dir(args.value("content"));
            from_recording.camera_pose = kinect_config(content, from_recording.camera).tracker.pose;  // ConfigError: exit 1
            auto reader = std::make_shared<const McapReader>(*recording);  // RecordError: exit 1
            sweep_recorded = collect_recorded_sweep(reader, *recording, from_recording);
            observations = sweep_recorded.observations;
            sweep.intrinsics = sweep_recorded.intrinsics;  // the camera's own (its lens too)
            std::fprintf(stderr, "cave calibrate-depth: %u frames, %u taken with the board still (%u while it moved), %u tracker reports\n",
                         sweep_recorded.frames, sweep_recorded.frames_paired, sweep_recorded.frames_moving, sweep_recorded.poses);
        } else if (simulate) {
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
    DepthCorrectionTable table(CorrectionTableLayout{}, sweep.intrinsics);
    if (coverage_dir) write_coverage_pictures(*coverage_dir, observations, sweep.intrinsics, near_mm, far_mm);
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
                   {"table",
                    {{"nodes", {table.nodes_x(), table.nodes_y()}},
                     {"cell_px", table.layout().cell_px},
                     {"bins", table.bins()},
                     {"bin_mm", table.layout().bin_mm},
                     {"range_mm", {table.layout().min_mm, table.layout().max_mm}},
                     {"file_bytes", std::filesystem::file_size(*out)}}},
                   {"seconds", seconds}};
    std::printf("cave calibrate-depth: %zu observations, %.1f %% of %u table cells observed -> %s\n", observations.size(), 100.0 * c.fraction(),
                c.cells, out->c_str());
    if (recording) {
        const HeldOutError e = held_out_error(table, sweep_recorded.held_out, sweep_recorded.intrinsics);
        report["recording"] = {{"frames", sweep_recorded.frames},
                               {"frames_paired", sweep_recorded.frames_paired},
                               {"frames_moving", sweep_recorded.frames_moving},
                               {"tracker_reports", sweep_recorded.poses}};
        report["held_out"] = {{"corners", e.corners}, {"mae_mm", {{"before", e.raw_mae_mm}, {"after", e.corrected_mae_mm}}}};
        std::printf("held-out frames (%zu corners): %.1f -> %.1f mm mean absolute error against the tracker\n", e.corners, e.raw_mae_mm,
                    e.corrected_mae_mm);
    }
    if (simulate) {
        report["poses"] = sweep.poses;
        report["held_out"] = simulated_held_out(sweep, table);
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
