#include "demo_session.hpp"

#include <cmath>
#include <cstdio>

#include "cave/scene/scene_systems.hpp"
#include "cave/scene/transform.hpp"

namespace cave {

DemoSession::DemoSession(SessionConfig config)
    : config_(std::move(config)), jobs_(config_.threads), behaviours_(BehaviourRegistry::with_builtins()) {
    world_.set_resource(Pcg32::from_seed(config_.seed));
    world_.set_resource_ref(jobs_);
    add_scene_systems(schedule_, assets_);
    scene_ = SceneLoader(world_, assets_, behaviours_).load_file(config_.scene);
    update_world_transforms(world_);
}

SessionResult DemoSession::run() {
    FixedStepClock clock(config_.clock);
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
    return r;
}

std::string hex64(std::uint64_t v) {
    char text[19];
    std::snprintf(text, sizeof text, "0x%016llx", static_cast<unsigned long long>(v));
    return text;
}

}  // namespace cave
