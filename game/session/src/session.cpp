#include "cave/session/session.hpp"
#include "cave/session/session_game.hpp"
#include "cave/session/session_input.hpp"
#include "cave/session/session_attachments.hpp"
#include "cave/session/session_audio.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <cstdio>
#include <chrono>
#include <stdexcept>
#include <thread>

#include "cave/render/scene_camera.hpp"
#include "cave/session/window_ui_input.hpp"
#include "session_internals.hpp"
#include "cave/cluster/mpi_link.hpp"
#include "cave/render/window.hpp"
#include "cave/glfw_input/glfw_devices.hpp"
#include "cave/physics/grab.hpp"
#include "cave/visuals/soft_body_mesh.hpp"
#include "cave/visuals/soft_body_scene.hpp"
#include "cave/scene/scene_systems.hpp"
#include "cave/scene/transform.hpp"
#include "cave/core/hash.hpp"
#include "cave/scene/components.hpp"
#include "cave/session/device_catalog.hpp"
#include "cave/physics/soft_body.hpp"
#include "cave/depth/head_tracking_device.hpp"

namespace cave {

namespace {

// A recording's depth cameras whose frames the head tracker follows now.
SessionInput::DeviceWrapper track_recorded_heads(const HeadTrackedCameras& cameras) {
    if (cameras.empty()) return {};
    return [cameras](std::unique_ptr<Device> d) -> std::unique_ptr<Device> {
        const auto it = cameras.find(d->id());
        if (it == cameras.end()) return d;
        return std::make_unique<HeadTrackingDevice>(std::move(d), it->second);
    };
}

}  // namespace

void Session::attach_to_recording(const std::string& name, const std::string& media_type, std::span<const std::uint8_t> data) {
    if (input_) input_->attach_at_end_of_recording(name, media_type, data);
}

bool Session::finish_recording() { return input_ && input_->finish_recording(); }

Session::~Session() = default;

Session::Session(SessionConfig config) : config_(std::move(config)), jobs_(config_.threads), behaviours_(BehaviourRegistry::with_builtins()) {
    world_.set_resource(Pcg32::from_seed(config_.seed));
    world_.set_resource_ref(jobs_);
    add_scene_systems(schedule_, assets_);
    load_scene();
    make_presentation();
    make_body_feed();
    make_input();
    if (!std::holds_alternative<std::monostate>(config_.input)) {
        // The trainee's head in the world: the sound's listener.
        head_entity_ = world_.create();
        world_.add<Name>(head_entity_, Name{"Head"});
        world_.add<Transform>(head_entity_, Transform(HeadPose{}.position));
        update_world_transforms(world_);
    }
    if (input_)
        schedule_.add(
            Phase::fixed_update, "input", [this](World&, const FrameContext& c) { apply_input(c); }, -1000);
    if (input_ && has_soft_bodies_ && !config_.game) {
        // Spray held with the aim ray on a soft body (the demo's banner) grabs it and drags it
        // along (the mouse on a desktop: the view is the aim, the left button Spray); before
        // the PBD step.
        schedule_.add(
            Phase::fixed_update, "physics.grab",
            [this](World& w, const FrameContext&) {
                const AimRay& aim = input_->actions().aim();
                update_soft_body_grab(w, grab_, aim.origin, aim.direction, input_->actions().button("Spray"));
            },
            -10);
    }
    if (config_.game) {
        config_.game->install(world_, assets_, schedule_, input_.get());
        update_world_transforms(world_);
    }
    make_avatar();
    if (config_.audio) {
        audio_ = std::make_unique<SessionAudio>(*config_.audio, config_.sound_dirs);
        schedule_.add(Phase::presentation, "audio",
                      [this](World& w, const FrameContext&) { audio_->update(w, head_entity_, input_.get(), config_.game.get()); });
    }
}

void Session::load_scene() {
    const ComponentReaders components = game_scene_components();
    SceneLoader loader(world_, assets_, behaviours_, &components);
    scene_ = loader.load_file(config_.scene);
    for (const std::filesystem::path& file : config_.prefabs) {
        // A prefab the scene instantiates itself (the demo scene's banner) is there already.
        std::error_code ec;
        const auto canonical = std::filesystem::weakly_canonical(file, ec);
        if (std::find(scene_.prefab_files.begin(), scene_.prefab_files.end(), canonical) != scene_.prefab_files.end()) continue;
        const JsonDocument doc = load_json_file(file);
        scene_.roots.push_back(loader.instantiate(ConfigNode(doc), file.parent_path()));
    }
    // Soft bodies (a scene's soft_body entities, the demo's banner): the engine's PBD system
    // in the fixed step and their meshes written each frame.
    world_.view<SoftBody>().each([&](SoftBody&) { has_soft_bodies_ = true; });
    if (has_soft_bodies_) {
        add_soft_body_systems(schedule_);
        add_soft_body_mesh_system(schedule_, assets_);
    }
    update_world_transforms(world_);
}

void Session::make_presentation() {
    if (config_.render && config_.render->display) {
        const DisplayConfig& display = *config_.render->display;
        const auto views = rig_views(display, config_.render->head, config_.render->rig_mode);
        frames_ = StereoFrameWriter(stereo_output(display.stereo));
        if (frames_.eyes() > 1 && config_.render->window && display.stereo != StereoMode::quad_buffer) {
            throw std::invalid_argument("Session: a window shows one image per frame, not stereo mode " + std::string(to_string(display.stereo)));
        }
        views_of_image(views, 0, rig_views_[0]);
        views_of_image(views, 1, rig_views_[1]);
    }
    if (config_.cluster) {
        if (!config_.render || !config_.render->display || config_.render->window)
            throw std::invalid_argument("Session: a render cluster draws a display rig's screens headless (a --display, no --window)");
        if (frames_.eyes() > 1)
            throw std::invalid_argument(std::string("Session: a render cluster draws one image per frame, not stereo mode ") +
                                        to_string(config_.render->display->stereo));
        cluster_ = std::make_unique<Cluster>(*config_.cluster, *config_.render->display);
        if (config_.render->wall_windows && config_.cluster->link->master() && !cluster_->own_screens.empty())
            throw std::invalid_argument("Session: with wall windows the master draws no screen");
    }
    if (cluster_ && config_.render->wall_windows && !cluster_->own_screens.empty()) {
        RenderSettings wall = *config_.render;
        wall.width = cluster_->own_rect.width;
        wall.height = cluster_->own_rect.height;
        presentation_ = std::make_unique<Presentation>(wall, assets_, std::make_unique<GlfwLibrary>(), &cluster_->own_screens, cluster_->own_rect);
    } else if (config_.render && config_.render->window) {
        presentation_ = std::make_unique<Presentation>(*config_.render, assets_, std::make_unique<GlfwLibrary>());
        fall_back_from_quad_buffer();
        schedule_.add(Phase::presentation, "render.present", [this](World&, const FrameContext& c) { present(c.time); });
    } else if (config_.render && config_.render->deferred) {
        if (cluster_) throw std::invalid_argument("Session: a render cluster draws every frame, not only those asked for");
        if (frames_.eyes() > 1)
            throw std::invalid_argument(std::string("Session: frames drawn on demand are one image each, not stereo mode ") +
                                        to_string(config_.render->display->stereo));
        // At the frame's place among the presentation systems, as a rendered run draws it.
        schedule_.add(Phase::presentation, "render.present", [this](World&, const FrameContext& c) {
            if (capture_packet_) encode_packet(c.time);
            if (!capture_) return;
            if (!presentation_) open_deferred_presentation();
            present(c.time);
            presentation_->target->finish();  // the sink has the image
            capture_ = nullptr;
        });
    } else if (config_.render) {
        RenderSettings target = *config_.render;
        if (cluster_) {
            // A rank draws its screens at their places in the output (the same viewports, so
            // the same pixels as one machine), into an image that ends where they end.
            target.width = std::max(1u, static_cast<std::uint32_t>(cluster_->own_rect.x) + cluster_->own_rect.width);
            target.height = std::max(1u, static_cast<std::uint32_t>(cluster_->own_rect.y) + cluster_->own_rect.height);
        }
        presentation_ = std::make_unique<Presentation>(target, assets_);
        std::filesystem::create_directories(config_.render->out_dir);
        if (cluster_) {
            presentation_->target->set_sink([this](std::uint64_t, const ImageRgba8& image) { cluster_->drawn = image; });
        } else {
            presentation_->target->set_sink([this](std::uint64_t submitted, const ImageRgba8& image) { deliver(submitted, image); });
        }
        schedule_.add(Phase::presentation, "render.present", [this](World&, const FrameContext& c) { present(c.time); });
    }
}

void Session::open_deferred_presentation() {
    presentation_ = std::make_unique<Presentation>(*config_.render, assets_);
    presentation_->target->set_sink([this](std::uint64_t, const ImageRgba8& image) {
        if (capture_) *capture_ = image;
    });
}

void Session::encode_packet(double simulation_time) {
    if (!config_.render->display) throw std::invalid_argument("Session: a frame packet carries a display rig's frame");
    FrameHeader h;
    h.frame = stepped_frames_;
    h.simulation_time = simulation_time;
    h.head_tracked = input_ && input_->head();
    h.head = h.head_tracked ? *input_->head() : config_.render->head;
    h.rig_to_world = view_rig();
    DrawList draws;
    build_draw_list(world_, assets_, draws);
    FramePacketEncoder encoder;  // fresh: a key packet, decodable alone
    const auto bytes = encoder.encode(h, draws, assets_);
    capture_packet_->assign(bytes.begin(), bytes.end());
    capture_packet_ = nullptr;
}

void Session::draw_packet(std::span<const std::byte> packet, ImageRgba8& image) {
    if (!config_.render || !config_.render->deferred || !config_.render->display)
        throw std::invalid_argument("Session: draws a packet only with a deferred render of a display rig");
    if (!presentation_) open_deferred_presentation();
    Presentation& p = *presentation_;
    FramePacketDecoder decoder;
    const FrameHeader h = decoder.decode(packet, p.draws, assets_);
    update_rig_views(h.head_tracked, h.head, h.rig_to_world);
    capture_ = &image;
    p.target->submit(p.draws, rig_views_[0]);
    p.target->finish();
    capture_ = nullptr;
}

// The session's input source, opened. It runs first in the fixed step, so every system of
// that step sees it.
void Session::make_input() {
    const bool window = presentation_ && presentation_->window && !cluster_;
    const bool node = cluster_ && !cluster_->settings.link->master();  // a render node never steps input
    const auto with_extras = [&](std::vector<std::unique_ptr<Device>> devices) {
        if (!node)
            for (const auto& make : config_.extra_devices) devices.push_back(make());
        return devices;
    };
    if (const auto* replay = std::get_if<ReplayInput>(&config_.input)) {
        const SessionInput::DeviceWrapper heads = track_recorded_heads(replay->track_heads);
        input_ = SessionInput::replay(replay->recording, config_.actions, replay->options,
                                      [this, heads](std::unique_ptr<Device> d) { return track_body(heads ? heads(std::move(d)) : std::move(d)); });
    } else if (const auto* simulated = std::get_if<SimulatedInput>(&config_.input)) {
        input_ = SessionInput::simulated(with_extras(track_body(simulated->make_devices())), config_.actions);
    } else if (const auto* resume = std::get_if<ResumeInput>(&config_.input)) {
        if (node) input_ = SessionInput::live({}, config_.actions);
        else
            input_ = SessionInput::resume(
                resume->recording, with_extras(track_body(make_live_devices(resume->live.devices, resume->live.content, resume->live.track_heads))),
                config_.actions);
    } else if (const auto* live = std::get_if<LiveInput>(&config_.input)) {
        std::vector<std::unique_ptr<Device>> devices;
        if (window) devices = make_window_devices(presentation_->window->handle());
        if (!node)
            for (auto& d : track_body(make_live_devices(live->devices, live->content, live->track_heads))) devices.push_back(std::move(d));
        input_ = SessionInput::live(with_extras(std::move(devices)), config_.actions);
    } else if (config_.record) {
        input_ = SessionInput::live({}, config_.actions);  // no device: the recording holds the session's metadata
    }
    if (input_ && config_.record) {
        McapWriterOptions options;
        // Live: lz4, the least CPU beside the devices; otherwise zstd, the smallest (depth
        // frames are large). docs/devices.md has the measurements.
        const bool live = std::holds_alternative<LiveInput>(config_.input) || std::holds_alternative<ResumeInput>(config_.input);
        options.compression = config_.record->compression.value_or(live ? Compression::lz4 : Compression::zstd);
        options.library = "cave-engine " CAVE_VERSION;
        SessionMetadata metadata = config_.record->metadata;
        // Simulated devices run on the session's clock: a replay can repeat it step for step.
        if (std::holds_alternative<SimulatedInput>(config_.input)) metadata.extra["clock"] = "session";
        if (config_.record->ring) input_->ring_to(config_.record->file, *config_.record->ring, config_.record->ring_bytes, metadata, options);
        else input_->record_to(config_.record->file, metadata, options);
        attach_session_files(input_->hub().streams(), config_.record->attach, config_.record->content,
                             [&](const std::string& name, const std::string& type, std::span<const std::uint8_t> data) {
                                 input_->attach_to_recording(name, type, data);
                             });
    }
}

// The target numbers its submissions; with two images per frame, even ones are the left
// eye and odd ones the right (the sink sees submissions in order).
void Session::deliver(std::uint64_t submitted, const ImageRgba8& image) {
    const std::uint32_t eyes = frames_.eyes();
    const std::uint64_t frame = submitted / eyes;
    const auto eye = static_cast<std::uint32_t>(submitted % eyes);
    char name[32];
    std::snprintf(name, sizeof name, "frame_%05llu.png", static_cast<unsigned long long>(frame));
    const bool composed = frames_.output() == StereoOutput::anaglyph || frames_.output() == StereoOutput::column_interleaved;
    if (frames_.add(config_.render->out_dir / name, eye, image).empty()) return;  // a composition's left eye
    if (!composed && config_.render->wall_images && config_.render->display) write_wall_images(frame, image, true);
    if (!composed && config_.render->frame_tap) config_.render->frame_tap(frame, image);
    ++presentation_->written;
}

void Session::fall_back_from_quad_buffer() {
    std::optional<DisplayConfig>& display = config_.render->display;
    if (!display || display->stereo != StereoMode::quad_buffer || presentation_->window->quad_buffer()) return;
    // One clear message, then mono: the head's centre, one image per frame.
    log_warn("render", "quad-buffer stereo: {}; showing mono", presentation_->window->quad_buffer_missing());
    display->stereo = StereoMode::mono;
    frames_ = StereoFrameWriter(stereo_output(display->stereo));
    const auto views = rig_views(*display, config_.render->head, config_.render->rig_mode);
    views_of_image(views, 0, rig_views_[0]);
    views_of_image(views, 1, rig_views_[1]);
}

void Session::update_rig_views(bool head_tracked, const HeadPose& head, const mat4& rig) {
    // Head tracked from the recording: the rig's views follow it every frame. A game
    // moves the rig through the world, the third person moves it behind the avatar: the
    // rig frame's views, seen from the world.
    const bool moved = config_.game || config_.render->third_person;
    if (!config_.render->display || !(head_tracked || moved)) return;  // the fixed views made at the start
    rig_views(*config_.render->display, head_tracked ? head : config_.render->head, config_.render->rig_mode, display_views_);
    if (moved) {
        const mat4 world_to_rig = glm::inverse(rig);
        for (DisplayView& v : display_views_) {
            v.view = v.view * world_to_rig;
            v.eye_position = vec3(rig * vec4(v.eye_position, 1.0f));
        }
    }
    for (std::uint32_t image = 0; image < 2; ++image) views_of_image(display_views_, image, rig_views_[image]);
}

void Session::apply_input(const FrameContext& context) {
    if (config_.record && config_.record->keep_requested && config_.record->keep_requested()) input_->request_keep();
    input_->step(seconds_to_ns(context.time + context.dt), context.dt);
    if (world_.alive(head_entity_)) {
        // The listener's head in the world: the rig's frame moves with the game's navigation.
        const HeadPose head = input_->head().value_or(HeadPose{input_->actions().head().position, input_->actions().head().orientation});
        const mat4 rig = config_.game ? config_.game->rig_to_world() : mat4(1.0f);
        Transform& t = world_.get<Transform>(head_entity_);
        t.set_position(vec3(rig * vec4(head.position, 1.0f)));
        t.set_rotation(glm::quat_cast(mat3(rig)) * head.orientation);
    }
}

void Session::present(double simulation_time) {
    Presentation& p = *presentation_;
    const std::uint64_t frame = presented_++;
    if (!p.window && !config_.render->deferred && frame % config_.render->every != 0) return;
    const bool head_tracked = input_ && input_->head();
    const HeadPose head = head_tracked ? *input_->head() : config_.render->head;
    const mat4 rig = view_rig();
    if (cluster_) {
        present_cluster(frame / config_.render->every, simulation_time, head_tracked, head, rig);
        return;
    }
    build_draw_list(world_, assets_, p.draws);
    if (config_.game) {
        const VkExtent2D size = p.window ? p.window->framebuffer_size() : VkExtent2D{p.target->width(), p.target->height()};
        const std::optional<UiInput> ui = p.window ? std::optional<UiInput>(poll_ui_input(p.window->handle())) : std::nullopt;
        if (size.width > 0 && size.height > 0)
            config_.game->draw_screen(p.draws.screen, {size.width, size.height}, simulation_time, ui ? &*ui : nullptr);
    }
    update_rig_views(head_tracked, head, rig);
    if (config_.render->display) {
        if (p.window) {
            if (p.window->quad_buffer()) {  // both eyes: the window puts each on its layer
                p.both_eyes.assign(rig_views_[0].begin(), rig_views_[0].end());
                p.both_eyes.insert(p.both_eyes.end(), rig_views_[1].begin(), rig_views_[1].end());
                p.draw_windows(p.both_eyes);
            } else {
                p.draw_windows(rig_views_[0]);
            }
        } else {
            p.target->submit(p.draws, rig_views_[0]);
            if (frames_.eyes() > 1) p.target->submit(p.draws, rig_views_[1]);
        }
        return;
    }
    if (p.window) {
        p.window->draw(*p.renderer, p.draws, [&](VkExtent2D size, std::vector<RenderView>& out) {
            out.push_back(choose_view(world_, p.draws, {0, 0, size.width, size.height}, config_.render->camera));
        });
        return;
    }
    const RenderView view = choose_view(world_, p.draws, {0, 0, p.target->width(), p.target->height()}, config_.render->camera);
    p.target->submit(p.draws, std::span<const RenderView>(&view, 1));
}

SessionResult Session::run_windowed() {
    Window& window = *presentation_->window;
    // Real time: the catch-up limit matters here (a stalled window must not spiral).
    FixedStepClock clock(config_.clock);
    const SteadyTimeSource time;
    const auto frame_limit = static_cast<std::uint64_t>(std::llround(config_.seconds * config_.fps));
    std::uint64_t frames = 0;
    Nanoseconds last = time.now();
    // It ends when the window closes, the frames run out, the game is over or a menu quits it.
    const auto game_done = [&] { return config_.game && (config_.game->quit_requested() || config_.game->finished()); };
    while (!presentation_->any_window_closed() && !game_done() && (frame_limit == 0 || frames < frame_limit)) {
        window.poll_events();
        const Nanoseconds now = time.now();
        schedule_.run_frame(world_, clock, now - last, &jobs_);
        last = now;
        ++frames;
    }
    if (input_ && !(config_.record && config_.record->keep_open_after_run)) input_->finish_recording();
    SessionResult r = result(clock, frames);
    r.images_written = window.frames_presented();
    return r;
}

std::uint64_t Session::state_hash() {
    std::uint64_t h = StateHasher{}.value(hash_scene_state(world_)).value(hash_soft_bodies(world_)).digest();
    if (config_.game) h = StateHasher{}.value(h).value(config_.game->state_hash()).digest();
    if (input_ && (std::holds_alternative<ReplayInput>(config_.input) || input_->samples() > 0))
        h = StateHasher{}.value(h).value(input_->digest()).digest();
    return h;
}

SessionResult Session::result(const FixedStepClock& clock, std::uint64_t frames) {
    SessionResult r;
    r.scene_name = scene_.name;
    r.entities = world_.entity_count();
    r.frames = frames;
    r.fixed_steps = clock.steps_taken();
    r.simulated_seconds = ns_to_seconds(clock.simulation_time());
    r.dropped_seconds = ns_to_seconds(clock.dropped_time());
    r.threads = jobs_.thread_count();
    r.state_hash = state_hash();
    if (input_) r.ring_kept = input_->kept();
    r.third_person = third_person_result();
    if (input_ && (std::holds_alternative<ReplayInput>(config_.input) || input_->samples() > 0)) {
        r.input_samples = input_->samples();
        r.input_digest = input_->digest();
    }
    if (audio_) {
        r.audio_device = audio_->ok() ? audio_->device_name() : "none";
        r.audio_error = audio_->error();
    }
    if (presentation_) {
        r.gpu_name = presentation_->gpu.device_name();
        r.validation_errors = presentation_->gpu.validation_errors();
    }
    return r;
}

// A manual clock is not real time: there is no spiral of death to guard against, so
// every frame may run all the steps its duration holds (a 10 Hz run loses nothing).
FixedStepClock Session::frame_clock() const {
    FixedStepConfig clock_config = config_.clock;
    const double steps_per_frame = 1e9 / config_.fps / static_cast<double>(clock_config.step);
    clock_config.max_catch_up_steps = std::max(clock_config.max_catch_up_steps, static_cast<int>(std::ceil(steps_per_frame)) + 1);
    return FixedStepClock(clock_config);
}

// Frame k ends at round(k / fps) seconds, so the total is exact whatever the rate and 30,
// 60 and 120 Hz runs of the same duration take the same fixed steps.
Nanoseconds Session::frame_end(std::uint64_t k) const { return static_cast<Nanoseconds>(std::llround(static_cast<double>(k) * 1e9 / config_.fps)); }

bool Session::step_frame() {
    if (!stepping_clock_) stepping_clock_.emplace(frame_clock());
    const auto frames = static_cast<std::uint64_t>(std::llround(config_.seconds * config_.fps));
    if (stepped_frames_ >= frames || (config_.game && config_.game->finished())) return false;
    schedule_.run_frame(world_, *stepping_clock_, frame_end(stepped_frames_ + 1) - frame_end(stepped_frames_), &jobs_);
    ++stepped_frames_;
    return true;
}

SessionResult Session::run() {
    if (cluster_ && !cluster_->settings.link->master()) return run_render_node();
    // A window's live input runs in real time. A replay or a scripted trainee keeps the
    // session clock in a window too, paced to the wall clock: the frames of a headless run.
    Window* const window = presentation_ && !cluster_ ? presentation_->window.get() : nullptr;
    const bool session_clock = std::holds_alternative<ReplayInput>(config_.input) || std::holds_alternative<SimulatedInput>(config_.input);
    if (window && !session_clock) return run_windowed();
    FixedStepClock clock = frame_clock();
    auto frames = static_cast<std::uint64_t>(std::llround(config_.seconds * config_.fps));
    if (window && frames == 0) frames = std::numeric_limits<std::uint64_t>::max();  // until the window is closed
    std::uint64_t frames_run = frames;
    Nanoseconds previous = 0;
    const SteadyTimeSource wall;
    const Nanoseconds wall_start = wall.now();
    // Sound on a sound card plays in real time, and so does a --realtime run: then the
    // session keeps pace with the wall clock (never ahead of it; late frames catch up).
    // Into a file sound is mixed in lock-step instead, exactly the frame's duration, however
    // fast or slow the frame was made. A restarted cluster job's fast-forward never waits.
    const bool paced = window || (audio_ && !config_.audio->lockstep) || config_.realtime;
    Nanoseconds pace_start = wall_start;
    if (cluster_ && input_ && input_->resumed_until()) {
        // A live session resumes where its recording ends if that is before the frame asked
        // for: the frames after it were the trainee's, and are not on record.
        const std::uint32_t every = config_.render ? config_.render->every : 1;
        std::uint64_t covered = 0;  // frames whose steps all lie within the recording
        while (static_cast<Nanoseconds>(std::llround(static_cast<double>(covered + 1) * 1e9 / config_.fps)) <= *input_->resumed_until()) ++covered;
        cluster_->settings.resume_frame = std::min<std::uint64_t>(cluster_->settings.resume_frame, covered / every);
    }
    if (cluster_) cluster_->stats.resume_frame = cluster_->settings.resume_frame;
    bool fast_forward = cluster_ && cluster_->settings.resume_frame > 0;
    for (std::uint64_t k = 1; k <= frames; ++k) {
        if (window) {
            window->poll_events();
            if (presentation_->any_window_closed()) {
                frames_run = k - 1;
                break;
            }
        }
        const Nanoseconds end = frame_end(k);
        if (fast_forward && (k - 1) / (config_.render ? config_.render->every : 1) >= cluster_->settings.resume_frame) {
            fast_forward = false;
            pace_start = wall.now() - previous;  // the walls go on from here, in real time
        }
        if (paced && !fast_forward)
            std::this_thread::sleep_for(std::chrono::nanoseconds(std::max<Nanoseconds>(0, pace_start + previous - wall.now())));
        schedule_.run_frame(world_, clock, end - previous, &jobs_);
        if (audio_) audio_->render_until(ns_to_seconds(end));
        previous = end;
        if (config_.game && config_.game->finished()) {
            frames_run = k;
            break;
        }
    }
    if (presentation_ && presentation_->target) presentation_->target->finish();  // the last frames' images
    if (input_ && !(config_.record && config_.record->keep_open_after_run)) input_->finish_recording();
    SessionResult r = result(clock, frames_run);
    if (presentation_) r.images_written = window ? window->frames_presented() : presentation_->written;
    r.wall_seconds = ns_to_seconds(wall.now() - wall_start);
    if (cluster_) {
        cluster_->stats.wall_seconds = r.wall_seconds;
        finish_cluster(r);
    }
    r.game_finished = config_.game && config_.game->finished();
    return r;
}

}  // namespace cave
