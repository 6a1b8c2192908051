#pragma once
// Volumetric soft bodies from voxels: every voxel inside a shape becomes a cube of eight
// shared particles split into five tetrahedra (alternating the split in a checkerboard so
// neighbouring cubes' face diagonals match), with a stretch constraint per tetrahedron
// edge. The paper's scene 2 body is made this way from a blob (physics_scenes.cpp).
#include <cstdint>
#include <functional>

#include "cave/physics/pbd.hpp"

namespace cave {

struct VoxelBodyRange {
    std::uint32_t first_particle = 0, particle_count = 0;
    std::uint32_t stretch = 0, tetrahedra = 0;
};

// Voxels (i, j, k) in [0, dims) whose centre `inside` accepts; voxel (0,0,0)'s corner at
// `origin`; total mass spread evenly over the particles.
VoxelBodyRange add_voxel_body(PbdSystem& system, vec3 origin, float voxel, glm::ivec3 dims, const std::function<bool(vec3 centre)>& inside,
                              float mass);

}  // namespace cave
