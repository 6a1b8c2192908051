#pragma once
// Procedural soft bodies: a rectangular cloth as a triangulated grid of particles with a
// stretch constraint per edge (rows, columns and one diagonal per quad) and a bending
// constraint per interior edge -- exactly the paper's counts (a 60 x 20 cloth: 1,200
// particles, 3,441 stretch, 3,285 bending).
#include <cstdint>
#include <vector>

#include "cave/physics/pbd.hpp"

namespace cave {

struct ClothSpec {
    vec3 origin{0.0f};  // corner of particle (0, 0)
    vec3 u{1.0f, 0.0f, 0.0f};  // full extent along the columns
    vec3 v{0.0f, 0.0f, 1.0f};  // full extent along the rows
    std::uint32_t columns = 10, rows = 10;  // particles per row / column
    float mass = 1.0f;  // kg, the whole cloth
    bool bending = true;
    bool pin_first_row = false;  // hang it from its first row
};

struct ClothRange {
    std::uint32_t first_particle = 0, particle_count = 0;
    std::uint32_t stretch = 0, bending = 0;  // constraints added
};

ClothRange add_cloth(PbdSystem& system, const ClothSpec& spec);

// The cloth's two triangles per grid cell (3 indices each, counter-clockwise seen along
// u x v's opposite), split along the (i, j) - (i + 1, j + 1) diagonal, for particles numbered
// from `first_particle`: what its constraints are built on, and what a mesh draws.
std::vector<std::uint32_t> cloth_triangles(const ClothSpec& spec, std::uint32_t first_particle);

}  // namespace cave
