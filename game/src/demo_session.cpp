#include "demo_session.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <chrono>
#include <stdexcept>
#include <thread>

#include "cave/render/scene_camera.hpp"
#include "display_views.hpp"
#include "demo_session_internals.hpp"
#include "cave/cluster/mpi_link.hpp"
#include "cave/render/window.hpp"
#include "cave/glfw_input/glfw_devices.hpp"
#include "cave/physics/grab.hpp"
#include "soft_body_mesh.hpp"
#include "soft_body_scene.hpp"
#include "cave/scene/scene_systems.hpp"
#include "cave/scene/transform.hpp"
#include "cave/core/hash.hpp"
#include "cave/scene/components.hpp"

namespace cave {

DemoSession::~DemoSession() = default;

DemoSession::DemoSession(SessionConfig config)
    : config_(std::move(config)), jobs_(config_.threads), behaviours_(BehaviourRegistry::with_builtins()) {
    world_.set_resource(Pcg32::from_seed(config_.seed));
    world_.set_resource_ref(jobs_);
    add_scene_systems(schedule_, assets_);
    const ComponentReaders components = game_scene_components();
    scene_ = SceneLoader(world_, assets_, behaviours_, &components).load_file(config_.scene);
    if (config_.banner) {
        // A banner on a pole by the crates, in a breeze: the PBD cloth as the engine runs
        // it (its own system in the fixed step, drawn as a dynamic mesh).
        ClothSpec spec;
        spec.columns = 24;
        spec.rows = 16;
        spec.origin = vec3(-3.4f, 2.7f, -0.8f);
        spec.u = vec3(1.6f, 0, 0);
        spec.v = vec3(0, -1.1f, 0);
        spec.mass = 0.3f;
        spec.pin_first_row = true;
        PbdSettings settings;
        settings.wind = vec3(2.5f, 0, 1.5f);
        settings.wind_drag = 0.8f;
        settings.damping = 0.2f;
        Material cloth;
        cloth.name = "banner";
        cloth.base_color_factor = vec4(0.85f, 0.12f, 0.1f, 1.0f);
        cloth.roughness = 0.9f;
        cloth.metallic = 0.0f;
        cloth.double_sided = true;
        spawn_cloth(world_, assets_, spec, cloth, settings, {{Collider::Kind::plane, vec3(0), vec3(0, 1, 0)}});
    }
    // Soft bodies from the scene file or the banner: the engine's PBD system in the fixed
    // step and their meshes written each frame.
    bool soft_bodies = false;
    world_.view<SoftBody>().each([&](SoftBody&) { soft_bodies = true; });
    if (soft_bodies) {
        add_soft_body_systems(schedule_);
        add_soft_body_mesh_system(schedule_, assets_);
    }
    update_world_transforms(world_);
    if (config_.render && config_.render->display) {
        const DisplayConfig& display = *config_.render->display;
        const auto views = rig_views(display, config_.render->head, config_.render->rig_mode);
        stereo_output_ = stereo_output(display.stereo);
        if (stereo_output_ != StereoOutput::single && config_.render->window) {
            throw std::invalid_argument("DemoSession: a window shows one image per frame, not stereo mode " + std::string(to_string(display.stereo)));
        }
        rig_views_[0] = to_render_views(views, 0);
        rig_views_[1] = to_render_views(views, 1);
    }
    if (config_.cluster) {
        if (!config_.render || !config_.render->display || config_.render->window)
            throw std::invalid_argument("DemoSession: a render cluster draws a display rig's screens headless (a --display, no --window)");
        if (stereo_output_ != StereoOutput::single)
            throw std::invalid_argument(std::string("DemoSession: a render cluster draws one image per frame, not stereo mode ") +
                                        to_string(config_.render->display->stereo));
        cluster_ = std::make_unique<Cluster>(*config_.cluster, *config_.render->display);
        if (config_.render->wall_windows && config_.cluster->link->master() && !cluster_->own_screens.empty())
            throw std::invalid_argument("DemoSession: with wall windows the master draws no screen");
    }
    if (cluster_ && config_.render->wall_windows && !cluster_->own_screens.empty()) {
        RenderSettings wall = *config_.render;
        wall.width = cluster_->own_rect.width;
        wall.height = cluster_->own_rect.height;
        presentation_ = std::make_unique<Presentation>(wall, assets_, std::make_unique<GlfwLibrary>());
    } else if (config_.render && config_.render->window) {
        presentation_ = std::make_unique<Presentation>(*config_.render, assets_, std::make_unique<GlfwLibrary>());
        schedule_.add(Phase::presentation, "render.present", [this](World&, const FrameContext& c) { present(c.time); });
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
    // Input: a recording replayed in lock-step, or a window's live keyboard, mouse and
    // gamepad (and the extinguisher's drivers when asked for). It runs first in the fixed step, so every system of that step sees it.
    auto actions = [this] {
        ActionMapConfig a = load_action_map(config_.input_map);
        if (config_.adjust_actions) config_.adjust_actions(a);
        return a;
    };
    if (config_.replay) {
        input_ = SessionInput::replay(config_.replay, actions(), config_.replay_options, config_.wrap_replayed);
    } else if (config_.simulated_devices) {
        input_ = SessionInput::simulated(config_.simulated_devices(), actions());
    } else if (cluster_ && config_.live_drivers) {
        // A live render cluster: the master has the hardware; the nodes never step input.
        if (!cluster_->settings.link->master()) input_ = SessionInput::live({}, actions());
        else if (config_.resume_from) input_ = SessionInput::resume(config_.resume_from, config_.live_drivers(), actions());
        else input_ = SessionInput::live(config_.live_drivers(), actions());
    } else if (presentation_ && presentation_->window && !cluster_) {
        std::vector<std::unique_ptr<Device>> devices;
        devices.push_back(make_glfw_keyboard(presentation_->window->handle()));
        devices.push_back(make_glfw_mouse(presentation_->window->handle()));
        devices.push_back(make_glfw_gamepad(0));
        if (config_.live_drivers)
            for (auto& d : config_.live_drivers()) devices.push_back(std::move(d));
        input_ = SessionInput::live(std::move(devices), actions());
    } else if (config_.record) {
        input_ = SessionInput::live({}, actions());  // no device: the recording holds the session's metadata
    }
    if (input_ && config_.record) {
        McapWriterOptions options;
        options.compression = Compression::zstd;  // depth frames are large; zstd costs little (docs/devices.md)
        options.library = std::string("cave-engine ") + CAVE_VERSION;
        SessionMetadata metadata = config_.record_metadata;
        // Simulated devices run on the session's clock: a replay can repeat it step for step.
        if (config_.simulated_devices) metadata.extra["clock"] = "session";
        input_->record_to(*config_.record, metadata, options);
    }
    if (config_.replay || config_.simulated_devices || (presentation_ && presentation_->window) || (cluster_ && config_.live_drivers)) {
        head_entity_ = world_.create();
        world_.add<Name>(head_entity_, Name{"Head"});
        world_.add<Transform>(head_entity_, Transform(HeadPose{}.position));
        update_world_transforms(world_);
    }
    if (input_) schedule_.add(Phase::fixed_update, "input", [this](World&, const FrameContext& c) { apply_input(c); }, -1000);
    if (input_ && config_.banner && !config_.game) {
        // Spray held with the aim ray on the banner grabs it and drags it along (the mouse on
        // a desktop: the view is the aim, the left button Spray); before the PBD step.
        schedule_.add(Phase::fixed_update, "physics.grab", [this](World& w, const FrameContext&) {
            const AimRay& aim = input_->actions().aim();
            update_soft_body_grab(w, grab_, aim.origin, aim.direction, input_->actions().button("Spray"));
        }, -10);
    }
    if (config_.game) {
        config_.game->install(world_, assets_, schedule_, input_.get());
        update_world_transforms(world_);
    }
    if (config_.audio) {
        audio_ = std::make_unique<SessionAudio>(*config_.audio, config_.sound_dirs);
        schedule_.add(Phase::presentation, "audio", [this](World& w, const FrameContext&) { audio_->update(w, head_entity_, input_.get(), config_.game.get()); });
    }
}

// The target numbers its submissions; with two images per frame, even ones are the left
// eye and odd ones the right. Anaglyph and interleaved output keep the left image until
// the right one arrives (the sink sees submissions in order).
void DemoSession::deliver(std::uint64_t submitted, const ImageRgba8& image) {
    Presentation& p = *presentation_;
    const bool two = stereo_output_ != StereoOutput::single;
    const auto frame = static_cast<unsigned long long>(two ? submitted / 2 : submitted);
    const bool right = two && submitted % 2 == 1;
    char name[48];
    if (stereo_output_ == StereoOutput::two_images) {
        std::snprintf(name, sizeof name, "frame_%05llu-%s.png", frame, right ? "right" : "left");
    } else {
        std::snprintf(name, sizeof name, "frame_%05llu.png", frame);
    }
    if (stereo_output_ == StereoOutput::anaglyph || stereo_output_ == StereoOutput::column_interleaved) {
        if (!right) {
            p.pending_left = image;
            return;
        }
        write_png(config_.render->out_dir / name, stereo_output_ == StereoOutput::anaglyph ? compose_anaglyph(p.pending_left, image)
                                                                                               : compose_column_interleaved(p.pending_left, image));
    } else {
        write_png(config_.render->out_dir / name, image);
        if (config_.render->wall_images && config_.render->display) write_wall_images(frame, image, true);
    }
    ++p.written;
}

void DemoSession::update_rig_views(bool head_tracked, const HeadPose& head, const mat4& rig) {
    // Head tracked from the recording: the rig's views follow it every frame. A game
    // moves the rig through the world: the rig frame's views, seen from the world.
    if (!config_.render->display || !(head_tracked || config_.game)) return;  // the fixed views made at the start
    rig_views(*config_.render->display, head_tracked ? head : config_.render->head, config_.render->rig_mode, display_views_);
    if (config_.game) {
        const mat4 world_to_rig = glm::inverse(rig);
        for (DisplayView& v : display_views_) {
            v.view = v.view * world_to_rig;
            v.eye_position = vec3(rig * vec4(v.eye_position, 1.0f));
        }
    }
    for (std::uint32_t image = 0; image < 2; ++image) to_render_views(display_views_, image, rig_views_[image]);
}

void DemoSession::apply_input(const FrameContext& context) {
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

void DemoSession::present(double simulation_time) {
    Presentation& p = *presentation_;
    const std::uint64_t frame = presented_++;
    if (!p.window && frame % config_.render->every != 0) return;
    const bool head_tracked = input_ && input_->head();
    const HeadPose head = head_tracked ? *input_->head() : config_.render->head;
    const mat4 rig = config_.game ? config_.game->rig_to_world() : mat4(1.0f);
    if (cluster_) {
        present_cluster(frame / config_.render->every, simulation_time, head_tracked, head, rig);
        return;
    }
    build_draw_list(world_, assets_, p.draws);
    update_rig_views(head_tracked, head, rig);
    if (config_.render->display) {
        if (p.window) {
            p.window->draw(*p.renderer, p.draws, [&](VkExtent2D, std::vector<RenderView>& out) {
                out.insert(out.end(), rig_views_[0].begin(), rig_views_[0].end());
            });
        } else {
            p.target->submit(p.draws, rig_views_[0]);
            if (stereo_output_ != StereoOutput::single) p.target->submit(p.draws, rig_views_[1]);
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

SessionResult DemoSession::run_windowed() {
    Window& window = *presentation_->window;
    // Real time: the catch-up limit matters here (a stalled window must not spiral).
    FixedStepClock clock(config_.clock);
    const SteadyTimeSource time;
    const auto frame_limit = static_cast<std::uint64_t>(std::llround(config_.seconds * config_.fps));
    std::uint64_t frames = 0;
    Nanoseconds last = time.now();
    while (!window.should_close() && (frame_limit == 0 || frames < frame_limit)) {
        window.poll_events();
        const Nanoseconds now = time.now();
        schedule_.run_frame(world_, clock, now - last, &jobs_);
        last = now;
        ++frames;
    }
    if (input_) input_->finish_recording();
    SessionResult r = result(clock, frames);
    r.images_written = window.frames_presented();
    return r;
}

SessionResult DemoSession::result(const FixedStepClock& clock, std::uint64_t frames) {
    SessionResult r;
    r.scene_name = scene_.name;
    r.entities = world_.entity_count();
    r.frames = frames;
    r.fixed_steps = clock.steps_taken();
    r.simulated_seconds = ns_to_seconds(clock.simulation_time());
    r.dropped_seconds = ns_to_seconds(clock.dropped_time());
    r.threads = jobs_.thread_count();
    r.state_hash = StateHasher{}.value(hash_scene_state(world_)).value(hash_soft_bodies(world_)).digest();
    if (config_.game) r.state_hash = StateHasher{}.value(r.state_hash).value(config_.game->state_hash()).digest();
    if (input_ && (config_.replay || input_->samples() > 0)) {
        r.input_samples = input_->samples();
        r.input_digest = input_->digest();
        r.state_hash = StateHasher{}.value(r.state_hash).value(r.input_digest).digest();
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

SessionResult DemoSession::run() {
    if (cluster_ && !cluster_->settings.link->master()) return run_render_node();
    if (presentation_ && presentation_->window) return run_windowed();
    // A manual clock is not real time: there is no spiral of death to guard against, so
    // every frame may run all the steps its duration holds (a 10 Hz run loses nothing).
    FixedStepConfig clock_config = config_.clock;
    const double steps_per_frame = 1e9 / config_.fps / static_cast<double>(clock_config.step);
    clock_config.max_catch_up_steps = std::max(clock_config.max_catch_up_steps, static_cast<int>(std::ceil(steps_per_frame)) + 1);
    FixedStepClock clock(clock_config);
    // Frame k ends at round(k / fps) seconds, so the total is exact whatever the rate and
    // 30, 60 and 120 Hz runs of the same duration take the same fixed steps.
    const auto frames = static_cast<std::uint64_t>(std::llround(config_.seconds * config_.fps));
    std::uint64_t frames_run = frames;
    Nanoseconds previous = 0;
    const SteadyTimeSource wall;
    const Nanoseconds wall_start = wall.now();
    // Sound on a sound card plays in real time, and so does a --realtime run: then the
    // session keeps pace with the wall clock (never ahead of it; late frames catch up).
    // Into a file sound is mixed in lock-step instead, exactly the frame's duration, however
    // fast or slow the frame was made. A restarted cluster job's fast-forward never waits.
    const bool paced = (audio_ && !config_.audio->lockstep) || config_.realtime;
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
        const Nanoseconds end = static_cast<Nanoseconds>(std::llround(static_cast<double>(k) * 1e9 / config_.fps));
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
    if (presentation_) presentation_->target->finish();  // the last frames' images
    if (input_) input_->finish_recording();
    SessionResult r = result(clock, frames_run);
    if (presentation_) r.images_written = presentation_->written;
    r.wall_seconds = ns_to_seconds(wall.now() - wall_start);
    if (cluster_) {
        cluster_->stats.wall_seconds = r.wall_seconds;
        finish_cluster(r);
    }
    r.game_finished = config_.game && config_.game->finished();
    return r;
}

std::string hex64(std::uint64_t v) {
    char text[19];
    std::snprintf(text, sizeof text, "0x%016llx", static_cast<unsigned long long>(v));
    return text;
}

}  // namespace cave
