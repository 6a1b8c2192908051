#include "cave/physics/soft_body.hpp"

#include "cave/core/hash.hpp"
#include "cave/core/log.hpp"
#include "cave/ecs/world.hpp"

namespace cave {

namespace {

// True when `now` has reached the next power of ten above what was warned of.
bool crossed(std::uint64_t now, std::uint64_t& warned) {
    std::uint64_t next = 1;
    while (next <= warned && next < UINT64_MAX / 10) next *= 10;
    if (now < next) return false;
    warned = now;
    return true;
}

void warn_of_abuse(Entity entity, SoftBody& body) {
    const PbdStats& stats = body.system->stats();
    if (crossed(stats.skipped_degenerate, body.warned.skipped_degenerate))
        log_warn("physics", "soft body {}: {} degenerate constraints skipped so far (zero-length edges, coincident particles, flat tetrahedra)",
                 entity.index, stats.skipped_degenerate);
    if (crossed(stats.clamped_speed, body.warned.clamped_speed))
        log_warn("physics", "soft body {}: {} particle speeds clamped to {} m/s so far (huge forces, steps or NaN)", entity.index,
                 stats.clamped_speed, body.system->settings.max_speed);
}

}  // namespace

void add_soft_body_systems(Schedule& schedule) {
    schedule.add(Phase::fixed_update, "physics.pbd", [](World& world, const FrameContext& context) {
        JobSystem* jobs = world.find_resource<JobSystem>();
        world.view<SoftBody>().each([&](Entity entity, SoftBody& body) {
            if (!body.system) return;
            body.system->settings.dt = static_cast<float>(context.dt);
            body.system->step(body.solver, jobs);
            warn_of_abuse(entity, body);
        });
    });
}

std::uint64_t hash_soft_bodies(World& world) {
    StateHasher h;
    world.view<SoftBody>().each([&](Entity entity, SoftBody& body) {
        h.value(entity.index);
        if (body.system) h.value(body.system->state_hash());
    });
    return h.digest();
}

}  // namespace cave
