#include "cave/crowd/crowd_component.hpp"

namespace cave {

void add_crowd_system(Schedule& schedule, int order) {
    schedule.add(
        Phase::fixed_update, "crowd.step",
        [](World& world, const FrameContext& context) {
            world.view<Crowd>().each([&](Crowd& crowd) {
                if (!crowd.system) return;
                if (crowd.sort_every > 0 && crowd.steps % crowd.sort_every == crowd.sort_every - 1) crowd.system->sort_spatially();
                crowd.system->step(static_cast<float>(context.dt), context.jobs);
                ++crowd.steps;
            });
        },
        order);
}

}  // namespace cave
