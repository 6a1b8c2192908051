#pragma once
// Position Based Dynamics (Müller et al. 2006) with XPBD compliance (Macklin et al. 2016),
// solved by graph-coloured Gauss-Seidel (Fratarcangeli & Pellacini 2014): the constraints
// of each type are grouped by colour, each colour stored contiguously; a colour's
// constraints share no particle, so they are projected in parallel, and the result is the
// same bit for bit as projecting them one by one in colour order -- whatever the thread count.
//
// Per step of `dt` (split into `substeps`): velocities get gravity, wind and external
// forces; positions are predicted; `iterations` times every constraint set is projected,
// colour by colour, then collisions; velocities are the change of position over the step,
// damped. Compliance (XPBD, m/N for stretch) makes stiffness independent of the iteration
// count and the step; 0 is the paper's infinitely stiff PBD.
#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "cave/core/job_system.hpp"
#include "cave/core/math.hpp"
#include "cave/physics/colouring.hpp"

namespace cave {

// Particles, one array per attribute (the paper's layout). inv_mass 0 pins a particle.
struct Particles {
    std::vector<vec3> position, previous, velocity, force;
    std::vector<float> inv_mass;

    std::uint32_t add(vec3 p, float inv_m);
    std::size_t size() const { return position.size(); }
};

// Constraint sets: indices and rest values per constraint, reordered by colour at
// finalize() so that colour k is [colour_start[k], colour_start[k + 1]). The colours come
// in three stages, each coloured on its own: stage s is colours [stage_colour_start[s],
// stage_colour_start[s + 1]). Stage 0 holds every constraint except, in a body big enough
// to be cut into slabs for the parallel solver, those across slab boundaries (stage 1:
// even boundaries, 2: odd; see engine/physics/src/pbd_parallel.hpp). The solvers project
// stage by stage: all three types of stage 0, then of stage 1, then 2.
struct StretchConstraints {
    std::vector<std::uint32_t> particles;  // 2 per constraint
    std::vector<float> rest;
    float compliance = 0.0f;
    std::vector<std::uint32_t> colour_start;
    std::array<std::uint32_t, 4> stage_colour_start{};
    std::size_t size() const { return rest.size(); }
};

// Isometric bending (Bergou et al. 2006): per interior edge (x0, x1) with opposite
// vertices x2, x3, C = 1/2 sum_ij Q_ij x_i . x_j, zero for the flat rest shape. Q is
// 3 / (A0 + A1) K K^T, rank one, so it is kept as k = sqrt(3 / (A0 + A1)) K: with
// v = sum_j k_j x_j, C = 1/2 |v|^2 and the gradient for x_i is k_i v.
struct BendingConstraints {
    std::vector<std::uint32_t> particles;  // 4 per constraint: edge, edge, opposite, opposite
    std::vector<std::array<float, 4>> k;
    float compliance = 0.0f;
    std::vector<std::uint32_t> colour_start;
    std::array<std::uint32_t, 4> stage_colour_start{};
    std::size_t size() const { return k.size(); }
};

// Tetrahedral volume (the paper's eqs. 5-14, inverse-mass weighted).
struct VolumeConstraints {
    std::vector<std::uint32_t> particles;  // 4 per constraint
    std::vector<float> rest;  // signed rest volume
    float compliance = 0.0f;
    std::vector<std::uint32_t> colour_start;
    std::array<std::uint32_t, 4> stage_colour_start{};
    std::size_t size() const { return rest.size(); }
};

struct Collider {
    enum class Kind { plane, sphere, capsule, box, cylinder } kind = Kind::plane;
    // plane: a point and b the normal; sphere: a centre; capsule: segment a-b; box: its
    // corners a (min) and b (max), axis-aligned; cylinder: its axis from a to b, flat caps.
    vec3 a{0.0f}, b{0.0f};
    float radius = 0.0f;  // sphere, capsule, cylinder
    float friction = 0.2f;  // share of the tangential motion removed on contact
};

// A point put `margin` outside a collider if it is nearer (as the solvers push a particle,
// without friction): where a kinematic particle a hand holds may go.
vec3 push_out(const Collider& collider, vec3 point, float margin);

// The colour-parallel solver's inner loops: AVX2 when the processor has it (automatic),
// or the scalar fallback; both give the serial solver's bits.
enum class PbdSimd { automatic, scalar, avx2 };

struct PbdSettings {
    float dt = 0.01f;  // the paper's 10 ms
    int iterations = 16;  // the paper's 16
    int substeps = 1;
    vec3 gravity{0.0f, -9.81f, 0.0f};
    vec3 wind{0.0f};  // m/s; drag on particles moving slower than the air
    float wind_drag = 0.0f;  // 1/s
    float damping = 0.0f;  // 1/s, on velocities
    float max_speed = 100.0f;  // m/s: a bound that keeps abuse (huge forces, dt) finite
    float collision_margin = 0.005f;
    PbdSimd simd = PbdSimd::automatic;  // avx2 on a processor without it falls back to scalar
};

enum class PbdSolver {
    serial,  // one thread, colour order, array-of-vec3 code: the reference
    colour_parallel,  // groups and colours over the job system, vectorised (pbd_parallel.hpp)
};

struct PbdStats {
    std::uint64_t skipped_degenerate = 0;  // zero-length edges, flat tetrahedra: no direction to push
    std::uint64_t clamped_speed = 0;
    std::uint64_t sync_points = 0;  // colour_parallel: times the threads waited for each other
};

namespace pbd_detail {
struct SolverState;
}

class PbdSystem {
public:
    PbdSystem();
    ~PbdSystem();
    PbdSystem(PbdSystem&&) noexcept;
    PbdSystem& operator=(PbdSystem&&) noexcept;

    Particles particles;
    StretchConstraints stretch;
    BendingConstraints bending;
    VolumeConstraints volume;
    std::vector<Collider> colliders;
    PbdSettings settings;

    void add_stretch(std::uint32_t a, std::uint32_t b);  // rest length from the current positions
    void add_bending(std::uint32_t e0, std::uint32_t e1, std::uint32_t o0, std::uint32_t o1);
    void add_tetrahedron(std::uint32_t a, std::uint32_t b, std::uint32_t c, std::uint32_t d);

    // Colours every set and reorders it by colour. Call after adding constraints.
    void finalize(ColouringOrder order = ColouringOrder::smallest_last);
    std::uint32_t colours(const std::vector<std::uint32_t>& colour_start) const {
        return colour_start.empty() ? 0 : static_cast<std::uint32_t>(colour_start.size() - 1);
    }

    void step(PbdSolver solver, JobSystem* jobs = nullptr);

    const PbdStats& stats() const { return stats_; }
    // "avx2" or "scalar": the kernels colour_parallel runs with under these settings.
    const char* simd_in_use() const;
    // colour_parallel: the particle groups no constraint crosses (see pbd_parallel.hpp).
    std::size_t independent_groups() const;
    // colour_parallel: the slabs the big groups were cut into (0: none was).
    std::size_t slabs() const;
    std::uint64_t state_hash() const;

private:
    void substep(float h, PbdSolver solver, JobSystem* jobs);
    void integrate(float h);
    void finish_substep(float h);
    // The serial reference: every iteration, colour by colour, then the collisions.
    void solve_iterations(float h);
    void project_stretch(std::uint32_t c, float alpha);
    void project_bending(std::uint32_t c, float alpha);
    void project_volume(std::uint32_t c, float alpha);
    void collide(std::uint32_t i, bool last_iteration);
    std::vector<float> stretch_lambda_, bending_lambda_, volume_lambda_;
    std::unique_ptr<pbd_detail::SolverState> parallel_;  // built at finalize()
    std::uint64_t skipped_ = 0;
    PbdStats stats_;
    bool finalized_ = false;
};

}  // namespace cave
