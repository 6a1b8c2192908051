#pragma once
// The crowd as an engine system: a Crowd component holds a CrowdSystem, and the
// fixed-update system steps every one at the fixed step through the frame's job system.
// (Drawing the agents is the game's glue -- game/visuals/src/crowd_mesh.cpp -- since the crowd does
// not know meshes and the scene does not know crowds.)
#include <memory>

#include "cave/crowd/crowd.hpp"
#include "cave/ecs/schedule.hpp"

namespace cave {

struct Crowd {
    std::shared_ptr<CrowdSystem> system;
    // Re-sort the agents along the floor every this many steps (0: never); pays from ~10k agents.
    std::uint32_t sort_every = 30;
    std::uint64_t steps = 0;
};

void add_crowd_system(Schedule& schedule, int order = 0);

}  // namespace cave
