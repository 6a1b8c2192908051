#pragma once
// The colour-parallel solver's inner loops. The working particles are one 16-byte record
// each -- x, y, z and the inverse mass -- so a constraint's particle is one 128-bit load
// and one store; eight constraints' particles, transposed in registers, fill AVX2
// registers coordinate by coordinate. (Separate x/y/z arrays need a gather per coordinate
// and a scalar store per coordinate and lane: measured 1.6x slower here.) The constraints
// themselves are one array per field.
//
// Every kernel does the serial reference's floating-point operations in the reference's
// order (pbd.cpp: glm's dot is (x*x + y*y) + z*z, cross and division per component, no
// fused multiply-add anywhere): the vector lanes and the scalar fallback give the
// reference's bits, which is what lets the tests demand equality with the serial solver.
// A constraint range passed to a constraint kernel must be one colour (no two constraints
// share a particle) and free of repeated particles within a constraint; the layout routes
// sets with such constraints to the scalar kernels, which update in place like the
// reference.
#include <cstdint>
#include <span>

namespace cave::pbd_detail {

constexpr float degenerate_length = 1e-9f;

// The solver's working copy of the particles during a substep.
struct WorkParticles {
    float* p;  // 4 per particle: x, y, z, inverse mass
    const float* prev;  // 4 per particle: the position at the start of the substep (friction needs it), 0
};

struct StretchSoa {
    const std::uint32_t* a;
    const std::uint32_t* b;
    const float* rest;
    float* lambda;
};

struct TetraSoa {  // tetrahedral volume
    const std::uint32_t* p[4];
    const float* rest;
    float* lambda;
};

struct BendingSoa {
    const std::uint32_t* p[4];
    const float* k[4];  // Q = k k^T (pbd.hpp)
    float* lambda;
};

// A collider with what the reference computes once per particle hoisted out (the same
// operations, so the same values).
struct ColliderSoa {
    int kind;  // 0 plane, 1 sphere, 2 capsule, 3 box, 4 cylinder
    float ax, ay, az;  // box: min
    float bx, by, bz;  // plane normal; capsule and cylinder end; box: max
    float abx, aby, abz;  // capsule: b - a
    float inv_ab_len2;  // capsule: 1 / max(dot(ab, ab), 1e-12)
    float reach;  // sphere/capsule: radius + margin
    float reach2;  // reach * reach
    float radius;  // cylinder
    float friction;
};

struct Kernels {
    const char* name;
    // Return how many constraints were skipped as degenerate.
    std::uint64_t (*stretch)(const WorkParticles&, const StretchSoa&, std::uint32_t begin, std::uint32_t end, float alpha);
    std::uint64_t (*tetra)(const WorkParticles&, const TetraSoa&, std::uint32_t begin, std::uint32_t end, float alpha);
    void (*bending)(const WorkParticles&, const BendingSoa&, std::uint32_t begin, std::uint32_t end, float alpha);
    // Particles [begin, end), every collider in order, as the reference's collide().
    void (*collide)(const WorkParticles&, std::span<const ColliderSoa>, float margin, std::uint32_t begin, std::uint32_t end, bool last_iteration);
};

const Kernels& scalar_kernels();
// Null when the compiler cannot build them or the processor lacks AVX2.
const Kernels* avx2_kernels();

}  // namespace cave::pbd_detail
