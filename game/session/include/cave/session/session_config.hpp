#pragma once
// What a session is asked to run (SessionConfig) and what it reports (SessionResult). Plain
// values: `cave run`'s planner (game/run) fills them in, tests write them by hand.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "cave/audio/audio_engine.hpp"
#include "cave/record/mcap.hpp"
#include "cave/core/clock.hpp"
#include "cave/depth/head_tracking_device.hpp"
#include "cave/display/display_config.hpp"
#include "cave/display/rig.hpp"
#include "cave/hal/device.hpp"
#include "cave/input/action_map.hpp"
#include "cave/record/mcap_reader.hpp"
#include "cave/record/replay.hpp"
#include "cave/record/session_recorder.hpp"
#include "cave/render/context.hpp"
#include "cave/render/image.hpp"
#include "cave/render/renderer.hpp"

namespace cave {

class SessionGame;
class MpiLink;

// The third-person mode (cave run --view third-person): the player's avatar (the skinned
// mannequin) stands where the trainee stands, and the display rig's views are drawn from
// behind it -- the rig's frame in the world moved by `eye_offset` (CAVE frame: +z is
// behind a trainee facing the centre wall, +y up), so the avatar appears in front of the
// trainee on the walls. The body tracker on `body_camera`'s depth frames (recorded,
// simulated or live) poses it; without one it stands under the tracked head. Presentation
// only: the session's state hash is the first person's.
struct ThirdPersonView {
    vec3 eye_offset{0.0f, 0.5f, 2.5f};
    std::string body_camera;  // a depth camera's id (kinect.0); empty: none
    KinectHeadConfig camera;  // its mount, intrinsics, background frames, correction
};

struct RenderSettings {
    std::uint32_t width = 1024;
    std::uint32_t height = 768;
    std::filesystem::path out_dir;  // frame_00000.png, ... (stereo pairs: frame_00000-left.png, -right.png)
    GpuOptions gpu;
    RendererOptions renderer;
    std::string camera;  // empty: the scene's primary camera
    std::optional<DisplayConfig> display;  // draw a display rig's views instead of the camera
    HeadPose head;
    RigMode rig_mode = RigMode::tracked;
    std::optional<ThirdPersonView> third_person;  // none: the first person
    bool window = false;  // a GLFW window in real time instead of PNG frames
    bool vsync = true;
    // The window on the primary monitor, at its size; with a display whose screens name
    // monitors ("monitor"), one borderless full-screen window per monitor, each showing its
    // screens (the HUD, keyboard and mouse in the one showing the output's middle).
    bool fullscreen = false;
    bool span = false;  // one borderless window over every monitor's desktop (the whole output, scaled to it)
    std::uint32_t every = 1;  // headless: render and write every Nth presentation frame only
    // Headless with a display: also each screen's part of the frame, as a render node of a
    // cluster writes it (DIR/wall-NAME/frame_NNNNN.png).
    bool wall_images = false;
    // A render cluster's ranks show their screens in a window each (a projector's output)
    // instead of writing them; the master draws none.
    bool wall_windows = false;
    // Headless: each written frame's image (frame number, the whole output) as it is written,
    // e.g. for the instructor's console's wall thumbnails. Not for a stereo composition.
    std::function<void(std::uint64_t frame, const ImageRgba8& image)> frame_tap;
    // Headless: draw only the frames asked for (Session::capture_next_frame), opening the
    // renderer for the first. Nothing is written. cave debrief forks its snapshots of the
    // simulation before any renderer (and its threads) exists.
    bool deferred = false;
};

// A render cluster (`cave run --cluster` under mpirun): the master (rank 0) runs the session
// and broadcasts a frame packet per presented frame; every rank draws its screens and waits
// at the swap barrier before it writes them. docs/cluster.md.
struct ClusterSettings {
    MpiLink* link = nullptr;  // this process's place in the job
    std::vector<std::uint32_t> screen_rank;  // per display screen: the rank that draws it
    std::uint64_t resume_frame = 0;  // frames before it are simulated, not drawn (a restart)
    std::filesystem::path progress_file;  // the master writes the last frame every wall showed
};

// What a cluster run measured (the master's view; per frame: the frames sent).
struct ClusterResult {
    std::uint32_t ranks = 0;
    std::uint64_t frames_sent = 0;
    std::vector<std::size_t> packet_bytes, body_bytes;  // per frame: on the wire, before compression
    std::vector<double> broadcast_s;  // per frame: the master's broadcast
    std::vector<double> barrier_s;  // per frame: the swap barrier as the last rank to reach it saw it
    std::vector<std::uint64_t> images_per_rank;
    std::uint64_t resume_frame = 0;  // the frame a restarted job went on from (at most the one asked for)
    double wall_seconds = 0;  // the master's frame loop
};

// Depth cameras whose frames the head tracker follows while the session runs, by device id
// (kinect.0, kinect.1): their mount, capture and tracker settings.
using HeadTrackedCameras = std::map<std::string, KinectHeadConfig>;

// Where a session's input comes from: one of these, or none (the scene alone).
// A recording replayed in lock-step with the simulation (its step log, when it has one,
// places every sample in the step it came in).
struct ReplayInput {
    std::shared_ptr<const McapReader> recording;
    ReplayOptions options;  // seek, loop, step log, session clock
    HeadTrackedCameras track_heads;  // recorded depth frames tracked now (a recorded head replays as it is)
};
// Devices simulated on the session's clock (a scripted trainee's Wii remote and
// extinguisher), polled in lock-step like a replay; made when the session starts.
struct SimulatedInput {
    std::function<std::vector<std::unique_ptr<Device>>()> make_devices;
};
// Real drivers on the host clock, from the device catalog (device_catalog.hpp). A window
// adds its keyboard, mouse and gamepad; on a render cluster only the master opens them.
struct LiveInput {
    std::vector<std::string> devices;  // catalog ids: wiimote.0, gpio.extinguisher, kinect.0, ...
    std::filesystem::path content;  // where their configs are (content/devices/*.json)
    HeadTrackedCameras track_heads;  // the cameras among them whose head tracker moves the rig
};
// A live render-cluster session restarted part-way: its own recording replayed step for
// step up to where its step log ends, then the live devices.
struct ResumeInput {
    LiveInput live;
    std::shared_ptr<const McapReader> recording;
};
using SessionSource = std::variant<std::monostate, ReplayInput, SimulatedInput, LiveInput, ResumeInput>;

// Keep the session's input in an MCAP file, with what a replay needs to run it again.
struct RecordSettings {
    std::filesystem::path file;
    SessionMetadata metadata;
    // The files that made the session, attached to the recording (with the configs of the
    // devices recorded, found under `content`): named by their path under `content` when
    // they are there, else by their file name.
    std::vector<std::filesystem::path> attach;
    std::filesystem::path content;
    // None: lz4 for a live session (the least CPU beside the devices), zstd otherwise.
    std::optional<Compression> compression;
    // run() leaves the recording open, for what the session made to be attached (cave run's
    // report.json) before Session::finish_recording() closes it. Closed with the session
    // in any case.
    bool keep_open_after_run = false;
    // Ring-buffer capture (cave run --record-ring): nothing written but the last `ring`
    // of samples, kept as file-0001.mcap, file-0002.mcap, ... when the instructor asks
    // (SessionInput::ring_to); `keep_requested`, polled every step, asks too (SIGUSR1).
    std::optional<Nanoseconds> ring;
    std::size_t ring_bytes = std::size_t{512} << 20;
    std::function<bool()> keep_requested;
};

struct SessionConfig {
    std::filesystem::path scene;
    // Entities added to the scene from prefab files (`cave run --banner`: the demo's cloth),
    // but for one the scene instantiates itself.
    std::vector<std::filesystem::path> prefabs;
    double seconds = 5.0;  // simulated duration (in a window: 0 runs until it is closed)
    double fps = 60.0;  // presentation rate of the frames
    unsigned threads = 0;  // 0: every core but one (JobSystem::default_thread_count)
    std::uint64_t seed = 1;
    FixedStepConfig clock{};
    std::optional<RenderSettings> render;  // none: simulate only
    SessionSource input;  // none: the scene alone
    ActionMapConfig actions;  // what the input means (content/input/default.json)
    // Devices added to a simulated or live session's own (the instructor's console): made
    // when the session starts, recorded with the rest. A replay brings its recorded ones.
    std::vector<std::function<std::unique_ptr<Device>()>> extra_devices;
    std::optional<RecordSettings> record;
    // Sound through OpenAL Soft (none: silent). A headless session with sound runs in real
    // time, since the output (a sound card, or the wave backend's file) plays in real time.
    std::optional<audio::AudioSettings> audio;
    std::vector<std::filesystem::path> sound_dirs;  // searched in order; clips found in none are synthesised
    std::shared_ptr<SessionGame> game;  // none: the scene alone
    std::optional<ClusterSettings> cluster;  // none: one process draws every screen
    bool realtime = false;  // headless: keep pace with the wall clock (never ahead of it)
};

// What the third person showed (SessionResult::third_person).
struct ThirdPersonResult {
    std::string body_camera;  // empty: none, the avatar stood under the head
    std::uint64_t body_frames = 0;  // the body camera's frames the body tracker looked at
    std::uint64_t posed_from_body = 0;  // presentation frames whose avatar was posed from a tracked body
    std::uint64_t under_head = 0;  // those it stood under the head (no body seen, or no camera)
};

struct SessionResult {
    std::string scene_name;
    std::size_t entities = 0;
    std::uint64_t frames = 0;
    std::uint64_t fixed_steps = 0;
    double simulated_seconds = 0;
    double dropped_seconds = 0;
    unsigned threads = 0;
    std::uint64_t state_hash = 0;
    std::uint64_t images_written = 0;
    bool game_finished = false;  // the game ended the session early
    std::string gpu_name;
    std::uint32_t validation_errors = 0;
    std::uint64_t input_samples = 0;  // replayed samples delivered
    std::uint64_t input_digest = 0;  // of every replayed sample (part of state_hash)
    std::string audio_device, audio_error;  // with audio: what played it, or why nothing did
    double wall_seconds = 0;  // the frame loop's real time (headless)
    std::optional<ClusterResult> cluster;
    std::vector<std::filesystem::path> ring_kept;  // with RecordSettings::ring: the files kept
    std::optional<ThirdPersonResult> third_person;  // with RenderSettings::third_person
};

}  // namespace cave
