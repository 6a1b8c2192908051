#pragma once
// Joint matrices for skinned meshes (glTF 2.0 section 3.7.3):
//   joint_matrix[j] = inverse(world(mesh node)) * world(joint j) * inverse_bind_matrix[j]
// so vertices skinned with them stay in the mesh node's space.
#include <vector>

#include "cave/core/math.hpp"
#include "cave/ecs/world.hpp"
#include "cave/scene/assets.hpp"

namespace cave {

// Uses cached world matrices: call update_world_transforms() first.
// `out` is resized to the joint count (reuse it between frames: no allocation).
void compute_joint_matrices(const World& world, const AssetStore& assets, Entity skinned_entity, std::vector<mat4>& out);

}  // namespace cave
