#pragma once
// The scene module's systems, in the order every engine program runs them:
//   fixed_update: behaviours (order 0), then animators (order 100)
//   late_update:  world transforms (order 0)
#include "cave/ecs/schedule.hpp"
#include "cave/scene/assets.hpp"

namespace cave {

void add_scene_systems(Schedule& schedule, const AssetStore& assets);

// A 64-bit hash of the scene state that matters for determinism: every entity's handle
// and local transform, in entity order, but for RenderOnly entities (what only shows the
// simulation). Same inputs, same seed => same hash, rendered or not.
std::uint64_t hash_scene_state(World& world);

}  // namespace cave
