#include "cave/scene/skinning.hpp"

#include "cave/scene/components.hpp"
#include "cave/scene/transform.hpp"

namespace cave {

void compute_joint_matrices(const World& world, const AssetStore& assets, Entity skinned_entity, std::vector<mat4>& out) {
    const auto& skinned = world.get<SkinnedMesh>(skinned_entity);
    const Skin& skin = assets.get(skinned.skin);
    const mat4 inverse_mesh = glm::inverse(world.get<Transform>(skinned_entity).world_matrix());
    out.resize(skinned.joints.size());
    for (std::size_t j = 0; j < skinned.joints.size(); ++j) {
        const auto* joint = world.try_get<Transform>(skinned.joints[j]);
        const mat4 joint_world = joint ? joint->world_matrix() : mat4(1.0f);
        const mat4 ibm = j < skin.inverse_bind_matrices.size() ? skin.inverse_bind_matrices[j] : mat4(1.0f);
        out[j] = inverse_mesh * joint_world * ibm;
    }
}

}  // namespace cave
