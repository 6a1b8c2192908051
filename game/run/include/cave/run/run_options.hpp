#pragma once
// `cave run`'s first step: its command line as a plain struct. Parsing reads no file and
// opens no device; it checks what the options alone can tell (a value's form, options that
// exclude or need each other) and throws cli::UsageError naming the option. The planner
// (run_plan.hpp) then reads the files and makes the session's configuration.
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "cave/core/math.hpp"
#include "cave/display/rig.hpp"
#include "cave/render/context.hpp"
#include "cave/render/renderer.hpp"

namespace cave {

struct RunOptions {
    bool help = false;
    bool json = false;  // print the summary as JSON instead of text
    std::optional<std::string> content;  // the content folder (default: found next to the program)

    // What runs.
    std::optional<std::string> scene;  // default: the scenario's, else content/scenes/demo.json
    std::optional<std::string> scenario;  // a training scenario: a name in content/scenarios or a file
    std::optional<std::string> bot;  // a scripted trainee's profile (with a scenario)
    std::optional<std::string> instructor;  // the instructor's keys at session times (with --bot)
    bool banner = false;  // add the demo's cloth banner (content/prefabs/banner.json)
    std::optional<std::string> input;  // the action map file (default content/input/default.json)

    // How long, how fast.
    std::optional<long long> frames;
    std::optional<double> seconds;
    double fps = 30;
    double step_ms = 10;
    std::optional<std::uint64_t> seed;  // default: the replay's, else 1
    unsigned threads = 0;  // 0: every core but one
    bool realtime = false;

    // Where the input comes from.
    std::optional<std::string> replay;
    double replay_from = 0;  // seconds into the recording
    bool replay_loop = false;
    bool from_attachments = false;  // replay with the recording's attached files (attached_content.hpp)
    std::optional<std::string> head_source;  // recorded, kinect, dtrack, natnet, vrpn or fixed
    std::optional<std::string> view;  // first-person or third-person (run_view.hpp)
    std::optional<std::vector<std::string>> devices;  // live drivers (a window, or a cluster's master)
    std::optional<std::string> record;  // keep the session in this MCAP file
    bool record_foxglove = false;  // the Foxglove channels in the --record file too
    std::optional<double> record_ring;  // seconds: keep only the last of them, written when asked
    double ring_mb = 512;
    std::optional<std::string> record_compression;  // --compression: lz4, zstd or none (checked)
    std::optional<std::string> trainee;  // the pseudonym kept with --record, in the report and the records
    std::optional<std::string> records;  // the training records' database (default: RecordStore::default_path)
    bool no_records = false;
    std::optional<std::string> console;  // [ADDR:]PORT of the instructor's console
    std::optional<std::string> console_token;

    // What is shown.
    std::string out = "out/run";
    bool no_render = false;
    bool window = false;
    bool fullscreen = false;  // --fullscreen: a window per monitor the screens name (else the primary's)
    bool span = false;  // --span: one window over every monitor
    bool vsync = true;
    std::optional<std::string> prefer_input;  // --prefer-input: the device the instructions name at first
    std::optional<bool> prediction;  // --prediction on|off; none: on (a replay: as recorded)
    std::optional<std::pair<std::uint32_t, std::uint32_t>> size;
    std::string camera;  // empty: the scene's primary camera
    std::optional<std::string> display;
    std::optional<vec3> head;  // in the rig frame; none: the display's default head
    double yaw_deg = 0;
    RigMode rig_mode = RigMode::tracked;
    std::optional<std::uint32_t> every;  // default: 1, scenarios 10
    bool wall_images = false;
    GpuOptions gpu;
    RendererOptions renderer;

    // A render cluster (under mpirun).
    bool cluster = false;
    bool wall_windows = false;
    std::optional<std::uint64_t> resume_frame;
    std::optional<std::string> resume_from;

    // Sound.
    bool audio = false;  // on the sound card
    std::optional<std::string> audio_wav;
    std::optional<std::string> audio_layout;  // stereo or 5.1; default: the display's speakers
    std::optional<std::string> audio_device;
    bool hrtf = false;
    bool wants_audio() const { return audio || audio_wav || audio_layout || audio_device || hrtf; }
};

// Throws cli::UsageError for an unknown option, a malformed value or options that exclude
// or need each other.
RunOptions parse_run_options(const std::vector<std::string>& argv);

// `cave run --help`.
std::string run_usage();

}  // namespace cave
