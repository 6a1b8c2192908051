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
#include <atomic>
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
// finalize() so that colour k is [colour_start[k], colour_start[k + 1]).
struct StretchConstraints {
    std::vector<std::uint32_t> particles;  // 2 per constraint
    std::vector<float> rest;
    float compliance = 0.0f;
    std::vector<std::uint32_t> colour_start;
    std::size_t size() const { return rest.size(); }
};

// Isometric bending (Bergou et al. 2006): per interior edge (x0, x1) with opposite
// vertices x2, x3, C = 1/2 sum_ij Q_ij x_i . x_j, zero for the flat rest shape.
struct BendingConstraints {
    std::vector<std::uint32_t> particles;  // 4 per constraint: edge, edge, opposite, opposite
    std::vector<std::array<float, 16>> q;
    float compliance = 0.0f;
    std::vector<std::uint32_t> colour_start;
    std::size_t size() const { return q.size(); }
};

// Tetrahedral volume (the paper's eqs. 5-14, inverse-mass weighted).
struct VolumeConstraints {
    std::vector<std::uint32_t> particles;  // 4 per constraint
    std::vector<float> rest;               // signed rest volume
    float compliance = 0.0f;
    std::vector<std::uint32_t> colour_start;
    std::size_t size() const { return rest.size(); }
};

struct Collider {
    enum class Kind { plane, sphere, capsule } kind = Kind::plane;
    vec3 a{0.0f}, b{0.0f};        // plane: a point and b the normal; sphere: a centre; capsule: segment a-b
    float radius = 0.0f;
    float friction = 0.2f;        // share of the tangential motion removed on contact
};

struct PbdSettings {
    float dt = 0.01f;            // the paper's 10 ms
    int iterations = 16;         // the paper's 16
    int substeps = 1;
    vec3 gravity{0.0f, -9.81f, 0.0f};
    vec3 wind{0.0f};             // m/s; drag on particles moving slower than the air
    float wind_drag = 0.0f;      // 1/s
    float damping = 0.0f;        // 1/s, on velocities
    float max_speed = 100.0f;    // m/s: a bound that keeps abuse (huge forces, dt) finite
    float collision_margin = 0.005f;
};

enum class PbdSolver {
    serial,        // one thread, colour order: the reference
    colour_parallel,
};

struct PbdStats {
    std::uint64_t skipped_degenerate = 0;  // zero-length edges, flat tetrahedra: no direction to push
    std::uint64_t clamped_speed = 0;
};

class PbdSystem {
public:
    Particles particles;
    StretchConstraints stretch;
    BendingConstraints bending;
    VolumeConstraints volume;
    std::vector<Collider> colliders;
    PbdSettings settings;

    void add_stretch(std::uint32_t a, std::uint32_t b);           // rest length from the current positions
    void add_bending(std::uint32_t e0, std::uint32_t e1, std::uint32_t o0, std::uint32_t o1);
    void add_tetrahedron(std::uint32_t a, std::uint32_t b, std::uint32_t c, std::uint32_t d);

    // Colours every set and reorders it by colour. Call after adding constraints.
    void finalize(ColouringOrder order = ColouringOrder::smallest_last);
    std::uint32_t colours(const std::vector<std::uint32_t>& colour_start) const {
        return colour_start.empty() ? 0 : static_cast<std::uint32_t>(colour_start.size() - 1);
    }

    void step(PbdSolver solver, JobSystem* jobs = nullptr);

    const PbdStats& stats() const { return stats_; }
    std::uint64_t state_hash() const;

private:
    void substep(float h, PbdSolver solver, JobSystem* jobs);
    void integrate(float h);
    void finish_substep(float h);
    // Every iteration, colour by colour, then the collisions: by one thread, or by a team
    // sharing each phase's range in chunks claimed from an atomic cursor. A phase may start
    // once every chunk of the one before is done -- not once every thread has arrived, so a
    // thread that another process keeps off its core holds up at most the chunk it holds.
    // A colour's constraints are independent, so any split gives the same bits.
    void solve_iterations(float h, unsigned thread, unsigned threads);
    void project_stretch(std::uint32_t c, float alpha);
    void project_bending(std::uint32_t c, float alpha);
    void project_volume(std::uint32_t c, float alpha);
    void collide(std::uint32_t i, bool last_iteration);
    std::vector<float> stretch_lambda_, bending_lambda_, volume_lambda_;
    // Parallel solve: per phase (iteration x (colours + collisions)) a claim cursor and a
    // done count; allocated when the phase count grows, not per frame.
    struct Phase {
        alignas(64) std::atomic<std::uint32_t> claimed{0};
        alignas(64) std::atomic<std::uint32_t> done{0};
    };
    std::unique_ptr<Phase[]> phases_;
    std::size_t phase_count_ = 0;
    std::unique_ptr<std::atomic<std::uint64_t>> skipped_ = std::make_unique<std::atomic<std::uint64_t>>(0);  // (boxed: keeps the system movable)
    PbdStats stats_;
    bool finalized_ = false;
};

}  // namespace cave
