// cave depth-sim: the synthetic depth camera's test sequences through the head tracker,
// with the error against the true head -- how well the tracker does, and what it sees.
#include <cstdio>
#include <iostream>

#include "cave/options/args.hpp"
#include "cave/tools/tool_commands.hpp"
#include "cave/sim_devices/depth_sequence_run.hpp"
#include "cave/sim_devices/depth_sequences.hpp"
#include "cave/options/render_options.hpp"

namespace cave {

namespace {

constexpr const char* depth_sim_usage = R"(usage: cave depth-sim [--sequence NAME[,NAME...]] [--seed N] [--no-error] [--no-noise]
                      [--lens FILE [--ignore-lens]] [--pictures DIR] [--json] [--gpu NAME]

Renders a scripted sequence with the synthetic depth camera -- the engine draws the CAVE
and posed people from the paper's Kinect mount (2.80 m up at the open side) into its depth
buffer, which becomes Kinect v1 millimetres with its systematic error (shaped like
Avetisyan et al.'s Table 1), quantisation, noise and dropouts -- runs the head tracker on
every frame at 30 Hz and compares it with the true head centre.

sequences: walking, bending, arm_raise, leaving, two_people, dark (default: all)

options:
  --sequence LIST  which sequences
  --seed N         the sensor's noise (default 1)
  --correction T   the camera's depth correction table (cave calibrate-depth --out T)
  --error-scale S  the systematic error's size against the paper's Table 1 (default 1)
  --no-error       no systematic depth error (what a perfect correction table would give)
  --no-noise       no noise, no quantisation
  --lens FILE      the sensor's lens (a cave calibrate-intrinsics file: fx, fy, cx, cy,
                   distortion) instead of the Kinect v1's nominal pinhole; the tracker is
                   told the same lens
  --ignore-lens    tell the tracker only the lens's pinhole (what an uncalibrated
                   distortion costs)
  --pictures DIR   every 15th frame as a PNG with the heads found ringed
  --json           {"sequences": [{"name", "frames", "frames_with_trainee", "detected",
                   "wrong_person", "took_a_hand", "rms_measured_m", "rms_filtered_m",
                   "max_measured_m", "jitter_measured_m", "jitter_filtered_m",
                   "ms_per_frame_tracking"}]}
  --gpu NAME       the Vulkan device (default: CAVE_GPU, else automatic)
  -h, --help       this text
)";

}  // namespace

int cmd_depth_sim(const std::vector<std::string>& argv) {
    const cli::Args args(argv, {{"sequence", "seed", "pictures", "gpu", "correction", "error-scale", "lens"},
                                {"help", "json", "no-error", "no-noise", "validation", "ignore-lens"},
                                0});
    if (args.flag("help")) {
        std::cout << depth_sim_usage;
        return 0;
    }
    std::vector<std::string> names = depth_sequence_names();
    if (auto list = args.value("sequence")) {
        names = cli::split_list(*list);
        for (const auto& n : names) {
            try {
                depth_sequence_duration(n);
            } catch (const std::invalid_argument& e) {
                throw cli::UsageError(std::string("--sequence: ") + e.what());
            }
        }
    }
    DepthSequenceOptions options;
    options.seed = static_cast<std::uint64_t>(args.integer_or("seed", 1, 0, 1ll << 62));
    options.sensor.systematic_scale = static_cast<float>(args.number_or("error-scale", 1.0, 0.0, 10.0));
    if (args.flag("no-error")) options.sensor.systematic_scale = 0.0f;
    if (args.flag("no-noise")) options.sensor.noise_scale = 0.0f, options.sensor.quantise = false;
    if (auto dir = args.value("pictures")) options.pictures = *dir;
    if (auto lens = args.value("lens")) {
        options.intrinsics = load_lens_model(*lens);  // ConfigError naming the file: exit 1
    }
    if (args.flag("ignore-lens")) {
        if (!args.value("lens")) throw cli::UsageError("--ignore-lens needs --lens FILE");
        options.tracker_intrinsics = options.intrinsics.pinhole();
    }
    DepthCorrectionTable table;
    if (auto t = args.value("correction")) {
        try {
            table = DepthCorrectionTable::load(*t);
        } catch (const std::runtime_error& e) {
            std::cerr << "cave depth-sim: " << e.what() << "\n";
            return 1;
        }
        options.correction = &table;
    }

    GpuContext gpu(gpu_options(args));
    Json out = {{"sequences", Json::array()}};
    if (!args.flag("json"))
        std::printf("%-11s %6s %8s %8s %6s %5s %9s %9s %8s %9s %9s %8s\n", "sequence", "frames", "trainee", "detected", "wrong", "hand", "rms mm",
                    "filt. mm", "max mm", "jitter mm", "filt. mm", "ms/frame");
    for (const std::string& name : names) {
        const DepthSequenceReport r = run_depth_sequence(gpu, name, options);
        if (args.flag("json")) {
            out["sequences"].push_back({{"name", r.sequence},
                                        {"frames", r.frames},
                                        {"frames_with_trainee", r.frames_with_trainee},
                                        {"detected", r.detected},
                                        {"wrong_person", r.wrong_person},
                                        {"took_a_hand", r.took_a_hand},
                                        {"rms_measured_m", r.rms_measured_m},
                                        {"rms_filtered_m", r.rms_filtered_m},
                                        {"max_measured_m", r.max_measured_m},
                                        {"jitter_measured_m", r.jitter_measured_m},
                                        {"jitter_filtered_m", r.jitter_filtered_m},
                                        {"ms_per_frame_tracking", r.ms_per_frame_tracking}});
        } else {
            std::printf("%-11s %6u %8u %8u %6u %5u %9.1f %9.1f %8.1f %9.1f %9.1f %8.2f\n", r.sequence.c_str(), r.frames, r.frames_with_trainee,
                        r.detected, r.wrong_person, r.took_a_hand, 1000 * r.rms_measured_m, 1000 * r.rms_filtered_m, 1000 * r.max_measured_m,
                        1000 * r.jitter_measured_m, 1000 * r.jitter_filtered_m, r.ms_per_frame_tracking);
        }
    }
    if (args.flag("json")) std::cout << out.dump(2) << "\n";
    return gpu.validation_errors() ? 1 : 0;
}

}  // namespace cave
