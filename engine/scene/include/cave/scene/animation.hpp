#pragma once
// Keyframe animation as glTF 2.0 defines it: STEP, LINEAR (slerp for rotations) and
// CUBICSPLINE (Hermite with per-key tangents) samplers driving node translation,
// rotation and scale.
#include "cave/core/math.hpp"
#include "cave/ecs/world.hpp"
#include "cave/scene/assets.hpp"

namespace cave {

// The sampler's value at time t (seconds), clamped to the first/last key outside the
// key range. Rotations come back normalised as (x, y, z, w) in a vec4.
vec4 sample(const AnimationSampler& sampler, AnimationPath path, float t);

// Applies every channel of `clip` at time t to the entities in node_entities.
void apply_clip(World& world, const AnimationClip& clip, const std::vector<Entity>& node_entities, float t);

// Advances every playing Animator by dt and applies its clip.
void update_animators(World& world, const AssetStore& assets, float dt);

}  // namespace cave
