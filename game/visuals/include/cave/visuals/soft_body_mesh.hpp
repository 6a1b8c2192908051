#pragma once
// Soft bodies on screen: a cloth entity (SoftBody + a dynamic mesh drawn by its
// MeshRenderer) and the late-update system that writes the particles into the mesh and
// recomputes its normals every frame. The glue between engine/physics and the scene's
// assets lives here because physics does not know meshes and the scene does not know PBD.
#include <cstdint>
#include <span>
#include <vector>

#include "cave/ecs/schedule.hpp"
#include "cave/physics/cloth.hpp"
#include "cave/physics/soft_body.hpp"
#include "cave/scene/assets.hpp"

namespace cave {

// Gives entity e the soft body, a dynamic mesh of its surface with `material` and a
// MeshRenderer; its Transform becomes the identity (the particles are in world space).
void attach_soft_body(World& world, AssetStore& assets, Entity e, SoftBody body, const Material& material);

Entity spawn_cloth(World& world, AssetStore& assets, const ClothSpec& spec, const Material& material, const PbdSettings& settings,
                   std::vector<Collider> colliders = {});

void add_soft_body_mesh_system(Schedule& schedule, AssetStore& assets);

// A mesh primitive's positions from particles and its normals from their triangles
// (area-weighted), and its bounds: a cloth as it moves (the soft bodies', the fire blanket).
void write_particle_mesh(std::span<const vec3> positions, std::span<const std::uint32_t> triangles, MeshPrimitive& prim);

}  // namespace cave
