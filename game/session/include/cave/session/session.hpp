#pragma once
// A session: a scene, and on it the game (if any), the input (a replay, simulated or live
// devices), the presentation (frames to PNG, a window, a render cluster's walls) and the
// sound, run frame by frame -- fixed simulation steps on a manual clock headless, in real
// time in a window. Every `cave run` is one; tests use it to check determinism across
// frame rates, thread counts and rendering. What it runs is a SessionConfig
// (session_config.hpp), what it ran a SessionResult.
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include "cave/core/clock.hpp"
#include "cave/core/job_system.hpp"
#include "cave/display/rig.hpp"
#include "cave/ecs/schedule.hpp"
#include "cave/physics/grab.hpp"
#include "cave/render/image.hpp"
#include "cave/render/render_view.hpp"
#include "cave/render/stereo_frames.hpp"
#include "cave/scene/assets.hpp"
#include "cave/scene/behaviour.hpp"
#include "cave/scene/scene_loader.hpp"
#include "cave/session/session_config.hpp"

namespace cave {

class SessionInput;
class SessionAudio;

class Session {
public:
    explicit Session(SessionConfig config);  // throws ConfigError for a bad scene, RenderError without Vulkan
    ~Session();
    SessionResult run();

    // Frame by frame, headless and unpaced (cave debrief): the frames run() makes, one per
    // call, on the same clock -- frame k ends at round(k / fps) seconds. step_frame() runs the
    // next one; false once the frames asked for are done or the game has finished.
    bool step_frame();
    std::uint64_t frames_stepped() const { return stepped_frames_; }
    // The state hash as SessionResult has it: the scene, the soft bodies, the game, the
    // input replayed (the simulation's alone).
    std::uint64_t state_hash();  // not const: the hashes walk the world's views
    // The next step_frame() draws its frame into `image` (the whole output image, as the
    // frame's PNG holds it). With RenderSettings::deferred the renderer opens on first use.
    void capture_next_frame(ImageRgba8& image) { capture_ = &image; }
    // With a display: the next step_frame() encodes its frame as a render cluster's key
    // frame packet (the draw list, the dynamic meshes, the head, the rig) instead of drawing
    // it; draw_packet() draws such a packet of a session of the same scene, as a cluster's
    // render node does -- the same pixels. cave debrief's renderer stays open this way
    // while the frames come from its snapshots. draw_packet throws PacketError for a packet
    // that does not fit this session's assets.
    void capture_next_packet(std::vector<std::byte>& packet) { capture_packet_ = &packet; }
    void draw_packet(std::span<const std::byte> packet, ImageRgba8& image);

    World& world() { return world_; }
    const AssetStore& assets() const { return assets_; }
    const LoadedScene& scene() const { return scene_; }
    const SessionInput* input() const { return input_.get(); }
    // With RecordSettings::keep_open_after_run: a file the session made, attached to its
    // recording (at the time of its last message), and the recording closed. No-ops
    // without a recording; finish_recording() twice closes once.
    void attach_to_recording(const std::string& name, const std::string& media_type, std::span<const std::uint8_t> data);
    bool finish_recording();  // true when this call closed it

private:
    // The constructor's steps, in order.
    void load_scene();  // the scene, the prefabs added to it, the soft bodies' systems
    void make_presentation();  // the renderer and its target (PNG frames, a window, a cluster's walls)
    void make_input();  // the input source, opened, and its recording

    // The third-person mode (session_third_person.cpp): the body tracker's feed, made before
    // the input so the body camera can be wrapped, and the avatar, after the game.
    struct ThirdPerson;
    std::unique_ptr<ThirdPerson> third_person_;
    void make_body_feed();
    void make_avatar();
    std::unique_ptr<Device> track_body(std::unique_ptr<Device> device) const;
    std::vector<std::unique_ptr<Device>> track_body(std::vector<std::unique_ptr<Device>> devices) const;
    mat4 view_rig() const;  // the rig's frame in the world that the views are drawn from
    std::optional<ThirdPersonResult> third_person_result() const;

    struct Presentation;  // the renderer and its target, when rendering
    void present(double simulation_time);
    void open_deferred_presentation();  // RenderSettings::deferred: the renderer, when a frame is asked for
    // The headless clock (every step a frame's duration holds) and where frame k ends.
    FixedStepClock frame_clock() const;
    Nanoseconds frame_end(std::uint64_t k) const;
    SessionResult run_windowed();
    // The rig's views of this frame (rig_views_) for a head and the rig's place in the world.
    void update_rig_views(bool head_tracked, const HeadPose& head, const mat4& rig_to_world);
    // Cluster (session_cluster.cpp): the master's side of present(), a render node's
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
    void fall_back_from_quad_buffer();  // a window without stereo presentation shows mono
    std::unique_ptr<SessionInput> input_;
    bool has_soft_bodies_ = false;
    SoftBodyGrab grab_;  // a soft body (the demo's banner) held by the aim ray
    std::unique_ptr<SessionAudio> audio_;
    Entity head_entity_;
    // A display rig's views per output image (the right eye's second image for pairs,
    // anaglyph and interleaved output): made once for a fixed head, again each frame when
    // the head is tracked or a game moves the rig.
    std::vector<RenderView> rig_views_[2];
    std::vector<DisplayView> display_views_;  // reused each frame when the head is tracked
    StereoFrameWriter frames_{StereoOutput::single};  // headless: the frames' files (a stereo pair's eyes)
    void deliver(std::uint64_t submitted, const ImageRgba8& image);
    std::uint64_t presented_ = 0;  // presentation frames so far (for RenderSettings::every)
    std::optional<FixedStepClock> stepping_clock_;  // step_frame()'s
    std::uint64_t stepped_frames_ = 0;
    ImageRgba8* capture_ = nullptr;  // where the next step_frame() draws (capture_next_frame)
    std::vector<std::byte>* capture_packet_ = nullptr;  // where it encodes its frame (capture_next_packet)
    void encode_packet(double simulation_time);
    void apply_input(const FrameContext& context);
};

}  // namespace cave
