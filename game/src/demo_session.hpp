#pragma once
// A headless session over a scene: load it, run the schedule frame by frame on a
// manual clock, report the state hash. `cave run` uses it until the game exists;
// tests use it to check determinism across frame rates and thread counts.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "cave/core/clock.hpp"
#include "cave/core/job_system.hpp"
#include "cave/core/rng.hpp"
#include "cave/ecs/schedule.hpp"
#include "cave/physics/grab.hpp"
#include "cave/display/rig.hpp"
#include "cave/render/context.hpp"
#include "cave/render/draw_list.hpp"
#include "cave/render/offscreen.hpp"
#include "cave/render/renderer.hpp"
#include "cave/scene/assets.hpp"
#include "cave/scene/behaviour.hpp"
#include "cave/scene/scene_loader.hpp"
#include "cave/audio/audio_engine.hpp"
#include "session_audio.hpp"
#include "session_input.hpp"

namespace cave {

class SessionInput;

// The game logic a session runs on top of its scene (a training scenario); the demo scene
// has none. The session calls install once, after the scene, the input and the renderer
// exist; the game adds its entities and systems to the schedule.
class SessionGame {
public:
    virtual ~SessionGame() = default;
    virtual void install(World& world, AssetStore& assets, Schedule& schedule, const SessionInput* input) = 0;
    // The display rig's frame in the world: navigation moves the CAVE through the scene,
    // the tracked head moves within it (the paper's FPS_Cave_Controller).
    virtual mat4 rig_to_world() const = 0;
    virtual std::uint64_t state_hash() const = 0;
    // The session may end before its duration (the fire is out, the agent is spent).
    virtual bool finished() const { return false; }
    // The extinguisher as the sound hears it (world frame); none: the Spray button at the
    // action map's aim ray.
    struct Discharge {
        bool spraying = false;
        float fill = 1;  // agent left, 0..1
        vec3 nozzle{0.0f}, direction{0, 0, -1};
    };
    virtual std::optional<Discharge> discharge() const { return std::nullopt; }
};

struct RenderSettings {
    std::uint32_t width = 1024;
    std::uint32_t height = 768;
    std::filesystem::path out_dir;  // frame_00000.png, ... (stereo pairs: frame_00000-left.png, -right.png)
    GpuOptions gpu;
    RendererOptions renderer;
    std::string camera;             // empty: the scene's primary camera
    std::optional<DisplayConfig> display;  // draw a display rig's views instead of the camera
    HeadPose head;
    RigMode rig_mode = RigMode::tracked;
    bool window = false;            // a GLFW window in real time instead of PNG frames
    bool vsync = true;
    std::uint32_t every = 1;        // headless: render and write every Nth presentation frame only
    // Headless with a display: also each screen's part of the frame, as a render node of a
    // cluster writes it (DIR/wall-NAME/frame_NNNNN.png).
    bool wall_images = false;
    // A render cluster's ranks show their screens in a window each (a projector's output)
    // instead of writing them; the master draws none.
    bool wall_windows = false;
};

class MpiLink;

// A render cluster (`cave run --cluster` under mpirun): the master (rank 0) runs the session
// and broadcasts a frame packet per presented frame; every rank draws its screens and waits
// at the swap barrier before it writes them. docs/cluster.md.
struct ClusterSettings {
    MpiLink* link = nullptr;                 // this process's place in the job
    std::vector<std::uint32_t> screen_rank;  // per display screen: the rank that draws it
    std::uint64_t resume_frame = 0;          // frames before it are simulated, not drawn (a restart)
    std::filesystem::path progress_file;     // the master writes the last frame every wall showed
};

// What a cluster run measured (the master's view; per frame: the frames sent).
struct ClusterResult {
    std::uint32_t ranks = 0;
    std::uint64_t frames_sent = 0;
    std::vector<std::size_t> packet_bytes, body_bytes;  // per frame: on the wire, before compression
    std::vector<double> broadcast_s;  // per frame: the master's broadcast
    std::vector<double> barrier_s;    // per frame: the swap barrier as the last rank to reach it saw it
    std::vector<std::uint64_t> images_per_rank;
    std::uint64_t resume_frame = 0;   // the frame a restarted job went on from (at most the one asked for)
    double wall_seconds = 0;          // the master's frame loop
};

struct SessionConfig {
    std::filesystem::path scene;
    double seconds = 5.0;      // simulated duration (in a window: 0 runs until it is closed)
    double fps = 60.0;         // presentation rate of the frames
    unsigned threads = 0;      // 0: every core but one (JobSystem::default_thread_count)
    std::uint64_t seed = 1;
    FixedStepConfig clock{};
    std::optional<RenderSettings> render;  // none: simulate only
    bool banner = true;                        // the demo's PBD cloth banner
    std::shared_ptr<const McapReader> replay;  // drive the session from a recording
    std::filesystem::path input_map;           // the action map (content/input/default.json)
    ReplayOptions replay_options;              // seek, loop
    // Wraps each replayed device (the head tracker on a recorded depth camera); none: as recorded.
    std::function<std::unique_ptr<Device>(std::unique_ptr<Device>)> wrap_replayed;
    // Changes the action map after it is loaded (another head source).
    std::function<void(ActionMapConfig&)> adjust_actions;
    std::optional<std::filesystem::path> record;  // keep the session's input in an MCAP file
    // A window session's hardware drivers besides keyboard, mouse and gamepad (the Wii
    // remote, the GPIO extinguisher); made when the session starts.
    std::function<std::vector<std::unique_ptr<Device>>()> live_drivers;
    // A restarted live cluster session (with cluster.resume_frame): its own recording up
    // to the restart, replayed step for step before the live drivers take over.
    std::shared_ptr<const McapReader> resume_from;
    // Sound through OpenAL Soft (none: silent). A headless session with sound runs in real
    // time, since the output (a sound card, or the wave backend's file) plays in real time.
    std::optional<audio::AudioSettings> audio;
    std::vector<std::filesystem::path> sound_dirs;  // searched in order; clips found in none are synthesised
    SessionMetadata record_metadata;              // what the recording says about the session
    std::shared_ptr<SessionGame> game;            // none: the scene alone
    std::optional<ClusterSettings> cluster;       // none: one process draws every screen
    bool realtime = false;  // headless: keep pace with the wall clock (never ahead of it)
    // Devices simulated on the session's clock (a scripted trainee's Wii remote and
    // extinguisher), polled in lock-step like a replay; recorded with --record.
    std::function<std::vector<std::unique_ptr<Device>>()> simulated_devices;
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
    bool game_finished = false;       // the game ended the session early
    std::string gpu_name;
    std::uint32_t validation_errors = 0;
    std::uint64_t input_samples = 0;  // replayed samples delivered
    std::uint64_t input_digest = 0;   // of every replayed sample (part of state_hash)
    std::string audio_device, audio_error;  // with audio: what played it, or why nothing did
    double wall_seconds = 0;          // the frame loop's real time (headless)
    std::optional<ClusterResult> cluster;
};

class DemoSession {
public:
    explicit DemoSession(SessionConfig config);  // throws ConfigError for a bad scene, RenderError without Vulkan
    ~DemoSession();
    SessionResult run();

    World& world() { return world_; }
    const AssetStore& assets() const { return assets_; }
    const LoadedScene& scene() const { return scene_; }
    const SessionInput* input() const { return input_.get(); }

private:
    struct Presentation;  // the renderer and its target, when rendering
    void present(double simulation_time);
    SessionResult run_windowed();
    // The rig's views of this frame (rig_views_) for a head and the rig's place in the world.
    void update_rig_views(bool head_tracked, const HeadPose& head, const mat4& rig_to_world);
    // Cluster (demo_session_cluster.cpp): the master's side of present(), a render node's
    // whole run, and the master's end of the job.
    struct Cluster;
    void present_cluster(std::uint64_t frame, double simulation_time, bool head_tracked, const HeadPose& head, const mat4& rig);
    SessionResult run_render_node();
    void finish_cluster(SessionResult& r);
    void write_wall_images(std::uint64_t frame, const ImageRgba8& image, bool all_screens);
    void show_walls(std::uint64_t frame);  // after the swap barrier: write them, in the background
    std::unique_ptr<Cluster> cluster_;
    SessionResult result(const FixedStepClock& clock, std::uint64_t frames);

    SessionConfig config_;
    JobSystem jobs_;
    AssetStore assets_;
    BehaviourRegistry behaviours_;
    World world_;
    Schedule schedule_;
    LoadedScene scene_;
    std::unique_ptr<Presentation> presentation_;
    std::unique_ptr<SessionInput> input_;
    SoftBodyGrab grab_;  // the banner held by the aim ray
    std::unique_ptr<SessionAudio> audio_;
    Entity head_entity_;
    // A display rig's views per output image (the right eye's second image for pairs,
    // anaglyph and interleaved output); the head is fixed until tracking lands.
    std::vector<RenderView> rig_views_[2];
    std::vector<DisplayView> display_views_;  // reused each frame when the head is tracked
    StereoOutput stereo_output_ = StereoOutput::single;
    void deliver(std::uint64_t submitted, const ImageRgba8& image);
    std::uint64_t presented_ = 0;  // presentation frames so far (for RenderSettings::every)
    void apply_input(const FrameContext& context);
};

std::string hex64(std::uint64_t v);

}  // namespace cave
