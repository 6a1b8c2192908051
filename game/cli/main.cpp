// cave: the CAVE fire-training engine's one program, with git-style subcommands.
#include <exception>
#if defined(__GLIBC__)
#include <malloc.h>
#endif
#include <iostream>
#include <string>
#include <vector>

#include "cave/core/config.hpp"
#include "cave/record/mcap.hpp"
#include "cave/render/vk.hpp"
#include "cave/options/args.hpp"
#include "cave/bench/bench_commands.hpp"
#include "cave/tools/tool_commands.hpp"
#include "commands.hpp"

namespace {

constexpr const char* usage = R"(usage: cave <command> [options]

commands:
  run          run a session: a training scenario or a scene, replayed, scripted or live, headless or in a window
  cluster      a render cluster on Open MPI (one process per wall), restarted when a rank dies
  render       render one frame of a scene or glTF model to a PNG, headless
  views        print the views a display rig makes for a head pose
  mirror-plan  the mirror stereo display study (paper Figs. 4-8) as CSV and SVG plots
  warp-check   each screen's projector correction (warp and blend, JSON or MPCDI) seen on a test pattern
  calibrate-projector  projectors' warp and blend from a camera's photographs of Gray codes (simulated or real)
  record       record devices (or the simulated ones) into an MCAP file
  replay-info  streams, rates, gaps, metadata and damage of a recording
  export       a recording for other tools: `cave export FILE --foxglove OUT` (Foxglove's schemas, with the game's events and state)
  mcap         recordings rewritten: `cave mcap recover` (a damaged file as a clean one), `filter` (some streams), `merge` (two as one)
  records      the training records: sessions listed by trainee, scenario or date, shown, exported (CSV, xAPI)
  debrief      a recorded session in the instructor's console: timeline, scrub bar, the walls at any moment
  devices      every device the build knows, and which are present now (with the reason when not)
  display-check  the monitors, quad-buffer stereo and hardware swap barrier a display rig asks for, and what is there
  scene-info   load a scene or glTF model and print its entity tree
  wiimote-decode  Wii remote input reports (hex lines) as JSON lines
  make-sounds  synthesise the game's sounds into WAV files
  make-models  the training scenarios' buildings as glTF models
  make-textures  the fire's flame flip-book, made from noise
  train-prediction  the physics prediction's models (SVR) for the particle effects
  predict-check  the prediction paper's evaluation: track errors and CPU time, predicted against simulated
  audio-check  a test tone at a position through the audio output (or into a WAV)
  depth-head   the heads in one depth frame (head-and-shoulders detector), text or JSON
  depth-skeleton  a person's 15 joints in one depth frame (geodesic extremes), text or JSON
  depth-sim    the synthetic depth camera's sequences through the head tracker, errors vs the truth
  calibrate-depth  the depth camera's correction table from a tracked checkerboard (simulated or recorded)
  calibrate-intrinsics  a camera's intrinsics and lens distortion from checkerboard images (OpenCV)
  usb-plan     USB buses and the bandwidth their devices claim; warns when a bus is over-committed
  kinect-motor the Kinect v1's tilt, LED and accelerometer (libusb)
  crowd-sim    a crowd scenario headless: emotion contagion time series, t50/t90, evacuation
  crowd-vv     the crowd's verification and validation suite (RiMEA, NIST TN 1822): a report
  fire-sim     one closed room through the two-zone smoke model, beside NFPA 92's correlation
  bench        benchmarks: `cave bench render`, `cave bench record`, `cave bench pbd`, `cave bench crowd`,
               `cave bench depth`, `cave bench cluster`, `cave bench console`,
               `cave bench debrief`, `cave bench smoke`

Run `cave <command> --help` for a command's options. `cave --version` prints the version.
Set CAVE_LOG=debug|info|warn|error|off for more or less logging.
)";

struct Command {
    const char* name;
    int (*run)(const std::vector<std::string>&);
};

constexpr Command commands[] = {
    {"run", cave::cmd_run},
    {"cluster", cave::cmd_cluster},
    {"render", cave::cmd_render},
    {"views", cave::cmd_views},
    {"mirror-plan", cave::cmd_mirror_plan},
    {"warp-check", cave::cmd_warp_check},
    {"calibrate-projector", cave::cmd_calibrate_projector},
    {"record", cave::cmd_record},
    {"replay-info", cave::cmd_replay_info},
    {"mcap", cave::cmd_mcap},
    {"export", cave::cmd_export},
    {"devices", cave::cmd_devices},
    {"display-check", cave::cmd_display_check},
    {"records", cave::cmd_records},
    {"debrief", cave::cmd_debrief},
    {"scene-info", cave::cmd_scene_info},
    {"wiimote-decode", cave::cmd_wiimote_decode},
    {"make-sounds", cave::cmd_make_sounds},
    {"make-models", cave::cmd_make_models},
    {"make-textures", cave::cmd_make_textures},
    {"train-prediction", cave::cmd_train_prediction},
    {"predict-check", cave::cmd_predict_check},
    {"audio-check", cave::cmd_audio_check},
    {"crowd-sim", cave::cmd_crowd_sim},
    {"crowd-vv", cave::cmd_crowd_vv},
    {"fire-sim", cave::cmd_fire_sim},
    {"depth-head", cave::cmd_depth_head},
    {"depth-skeleton", cave::cmd_depth_skeleton},
    {"depth-sim", cave::cmd_depth_sim},
    {"calibrate-depth", cave::cmd_calibrate_depth},
    {"calibrate-intrinsics", cave::cmd_calibrate_intrinsics},
    {"usb-plan", cave::cmd_usb_plan},
    {"kinect-motor", cave::cmd_kinect_motor},
    {"bench", cave::cmd_bench},
};

// Mesa's CPU rasteriser (lavapipe: every headless run, CI, the benchmarks) allocates and
// frees vertex and bin storage of a few megabytes on every draw. Under glibc's default
// thresholds those come as fresh mmapped pages and go back at free, so each frame
// page-faults its way through them again (measured: 23 vs 13 ms for the 1024x768 bench
// frame). These are the values glibc itself adapts towards after its first large frees;
// fixing them from the start removes the churn. Freed memory up to 64 MB stays in the
// process.
void keep_large_allocations_mapped() {
#if defined(__GLIBC__)
    mallopt(M_MMAP_THRESHOLD, 32 << 20);
    mallopt(M_TRIM_THRESHOLD, 64 << 20);
#endif
}

}  // namespace

int main(int argc, char** argv) {
    keep_large_allocations_mapped();
    const std::vector<std::string> all(argv + 1, argv + argc);
    if (all.empty() || all[0] == "--help" || all[0] == "-h" || all[0] == "help") {
        std::cout << usage;
        return all.empty() ? 2 : 0;
    }
    if (all[0] == "--version") {
        std::cout << "cave " << CAVE_VERSION << "\n";
        return 0;
    }
    const std::vector<std::string> rest(all.begin() + 1, all.end());
    for (const auto& c : commands) {
        if (all[0] != c.name) continue;
        try {
            return c.run(rest);
        } catch (const cave::cli::UsageError& e) {
            std::cerr << "cave " << c.name << ": " << e.what() << "\n(see cave " << c.name << " --help)\n";
            return 2;
        } catch (const cave::RenderError& e) {
            std::cerr << "cave " << c.name << ": error: " << e.what() << "\n";
            return 1;
        } catch (const cave::RecordError& e) {
            std::cerr << "cave " << c.name << ": error: " << e.what() << "\n";
            return 1;
        } catch (const cave::ConfigError& e) {
            std::cerr << "cave " << c.name << ": error: " << e.what() << "\n";
            return 1;
        } catch (const std::exception& e) {
            std::cerr << "cave " << c.name << ": error: " << e.what() << "\n";
            return 1;
        }
    }
    std::cerr << "cave: unknown command '" << all[0] << "'\n\n" << usage;
    return 2;
}
