#include "demo_session.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "cave/render/scene_camera.hpp"
#include "cave/scene/scene_systems.hpp"
#include "cave/scene/transform.hpp"

namespace cave {

struct DemoSession::Presentation {
    Presentation(const RenderSettings& settings, const AssetStore& assets)
        : gpu(settings.gpu), renderer(gpu, assets, VK_FORMAT_R8G8B8A8_SRGB, 2), target(gpu, renderer, settings.width, settings.height) {}
    GpuContext gpu;
    Renderer renderer;
    OffscreenTarget target;
    DrawList draws;
    std::uint64_t written = 0;
};

DemoSession::~DemoSession() = default;

DemoSession::DemoSession(SessionConfig config)
    : config_(std::move(config)), jobs_(config_.threads), behaviours_(BehaviourRegistry::with_builtins()) {
    world_.set_resource(Pcg32::from_seed(config_.seed));
    world_.set_resource_ref(jobs_);
    add_scene_systems(schedule_, assets_);
    scene_ = SceneLoader(world_, assets_, behaviours_).load_file(config_.scene);
    update_world_transforms(world_);
    if (config_.render) {
        presentation_ = std::make_unique<Presentation>(*config_.render, assets_);
        std::filesystem::create_directories(config_.render->out_dir);
        presentation_->target.set_sink([this](std::uint64_t frame, const ImageRgba8& image) {
            char name[32];
            std::snprintf(name, sizeof name, "frame_%05llu.png", static_cast<unsigned long long>(frame));
            write_png(config_.render->out_dir / name, image);
            ++presentation_->written;
        });
        schedule_.add(Phase::presentation, "render.present", [this](World&, const FrameContext&) { present(); });
    }
}

void DemoSession::present() {
    Presentation& p = *presentation_;
    build_draw_list(world_, assets_, p.draws);
    const RenderView view = choose_view(world_, p.draws, {0, 0, p.target.width(), p.target.height()}, config_.render->camera);
    p.target.submit(p.draws, std::span<const RenderView>(&view, 1));
}

SessionResult DemoSession::run() {
    // A manual clock is not real time: there is no spiral of death to guard against, so
    // every frame may run all the steps its duration holds (a 10 Hz run loses nothing).
    FixedStepConfig clock_config = config_.clock;
    const double steps_per_frame = 1e9 / config_.fps / static_cast<double>(clock_config.step);
    clock_config.max_catch_up_steps = std::max(clock_config.max_catch_up_steps, static_cast<int>(std::ceil(steps_per_frame)) + 1);
    FixedStepClock clock(clock_config);
    // Frame k ends at round(k / fps) seconds, so the total is exact whatever the rate and
    // 30, 60 and 120 Hz runs of the same duration take the same fixed steps.
    const auto frames = static_cast<std::uint64_t>(std::llround(config_.seconds * config_.fps));
    Nanoseconds previous = 0;
    for (std::uint64_t k = 1; k <= frames; ++k) {
        const Nanoseconds end = static_cast<Nanoseconds>(std::llround(static_cast<double>(k) * 1e9 / config_.fps));
        schedule_.run_frame(world_, clock, end - previous, &jobs_);
        previous = end;
    }
    SessionResult r;
    r.scene_name = scene_.name;
    r.entities = world_.entity_count();
    r.frames = frames;
    r.fixed_steps = clock.steps_taken();
    r.simulated_seconds = ns_to_seconds(clock.simulation_time());
    r.dropped_seconds = ns_to_seconds(clock.dropped_time());
    r.threads = jobs_.thread_count();
    r.state_hash = hash_scene_state(world_);
    if (presentation_) {
        presentation_->target.finish();
        r.images_written = presentation_->written;
        r.gpu_name = presentation_->gpu.device_name();
        r.validation_errors = presentation_->gpu.validation_errors();
    }
    return r;
}

std::string hex64(std::uint64_t v) {
    char text[19];
    std::snprintf(text, sizeof text, "0x%016llx", static_cast<unsigned long long>(v));
    return text;
}

}  // namespace cave
