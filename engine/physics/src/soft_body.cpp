#include "cave/physics/soft_body.hpp"

#include "cave/core/hash.hpp"
#include "cave/ecs/world.hpp"

namespace cave {

void add_soft_body_systems(Schedule& schedule) {
    schedule.add(Phase::fixed_update, "physics.pbd", [](World& world, const FrameContext& context) {
        JobSystem* jobs = world.find_resource<JobSystem>();
        world.view<SoftBody>().each([&](SoftBody& body) {
            if (!body.system) return;
            body.system->settings.dt = static_cast<float>(context.dt);
            body.system->step(body.solver, jobs);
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
