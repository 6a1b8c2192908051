#pragma once
// The colour-parallel solver's own copy of the problem, built at finalize().
//
// Sync points are what a colour-parallel Gauss-Seidel pays for (one per colour per
// iteration in the paper: 16 x (73 + 142) for its scene 2). Most scenes are several
// bodies that share no particle -- sixteen cloths, four flags, a banner and a hose -- and
// a body can be solved start to end by one thread with no sync at all. So the particles
// are cut into *groups*: contiguous particle ranges that no constraint crosses (tiny ones
// merged). Each group's constraints are stored together, colour by colour, one array per
// field; the particles as 16-byte records (pbd_kernels.hpp). Per substep, groups that are a fair share of the work or less are
// claimed whole by the threads (largest first, from an atomic cursor: a thread that
// another process keeps off its core holds up only the group it holds); a group bigger
// than a fair share is solved by the whole team, colour by colour, with the phases of the
// first solver.
//
// One big body (the paper's scene 2) is one group, and colour phases on it move its
// particles between the cores' caches at every colour. So a big group is cut into 2-4
// *slabs* of consecutive particles (generators number particles in space order), if no
// constraint reaches past the next slab; then an iteration is three phases instead of one
// per colour: every slab's inner constraints (slabs share no particle), the constraints
// across even slab boundaries, then across odd ones (Jolt solves soft bodies in groups
// the same way). The colouring is made per stage and the serial reference runs stage by
// stage (pbd.hpp: stage_colour_start), so it still gives the same bits.
//
// Groups share no particle and a colour's constraints share none either, so any split
// gives the serial solver's bits; the kernels see to the arithmetic (pbd_kernels.hpp).
#include <array>
#include <atomic>
#include <cstdint>
#include <memory>
#include <vector>

#include "pbd_kernels.hpp"

namespace cave {
class JobSystem;
class PbdSystem;
struct Particles;
struct Collider;
struct PbdSettings;
struct PbdStats;
}  // namespace cave

namespace cave::pbd_detail {

struct Range {
    std::uint32_t begin = 0, end = 0;
};

// One constraint type in solver order: group by group, colour by colour.
struct ConstraintLayout {
    std::vector<std::uint32_t> index[4];
    std::vector<float> rest;
    std::vector<float> k[4];  // bending only
    std::vector<float> lambda;
    std::vector<Range> colours;  // one per (group, colour) with constraints, in order
    bool repeats_particle = false;  // a constraint names a particle twice: scalar kernels
};

// Where the particles go: groups no constraint crosses, and the slabs of big groups.
struct Partition {
    std::vector<std::uint32_t> group_start;  // first particle of each group
    std::vector<std::uint64_t> group_cost;
    std::vector<std::vector<std::uint32_t>> slab_start;  // per group: empty, or slabs + 1 particle bounds
    std::vector<std::uint32_t> group_of;  // per particle
    struct Place {
        std::uint32_t group = 0;
        std::uint32_t unit = 0;  // slab s: s; boundary between slabs b and b + 1: slabs + b
        std::uint32_t stage = 0;  // 0 inside a slab (or no slabs), 1 even boundary, 2 odd boundary
    };
    Place place(const std::uint32_t* particles, std::uint32_t arity) const;
};

Partition partition_particles(const PbdSystem& system);

struct Group {
    std::uint32_t first_particle = 0, end_particle = 0;
    Range stretch, bending, volume;  // into ConstraintLayout::colours: all of the group's runs
    std::uint64_t cost = 0;  // particles + weighted constraints
    std::vector<std::uint32_t> slab_start;  // empty: no slabs
    std::vector<Range> units[3];  // with slabs, per type (stretch, bending, volume), per unit
    std::uint32_t slabs() const { return slab_start.empty() ? 0 : static_cast<std::uint32_t>(slab_start.size() - 1); }
};

struct Phase {
    alignas(64) std::atomic<std::uint32_t> claimed{0};
    alignas(64) std::atomic<std::uint32_t> done{0};
};

struct SolverState {
    ConstraintLayout stretch, bending, volume;
    std::vector<Group> groups;  // in particle order, covering every particle
    std::vector<std::uint32_t> by_cost;  // group indices, most expensive first
    std::uint64_t total_cost = 0;
    std::uint32_t particle_count = 0;

    // Working particles of a substep: records of x, y, z, inverse mass; and x, y, z, 0 at its start.
    std::vector<float> records, previous;
    // Per substep: the schedule, the phases of the team-solved groups, the collider table.
    std::vector<std::uint32_t> whole, shared;  // group indices: claimed whole / solved by the team
    // The whole groups, in particle order, cut into one home range per thread: a thread
    // solves its own range first, then takes what is left of the others'. The same thread
    // gets the same groups frame after frame, so their particles and constraints stay in
    // its core's cache (claiming from one shared cursor moved half of them every frame).
    struct alignas(64) Home {
        std::atomic<std::uint32_t> next{0};
        std::uint32_t end = 0;
    };
    std::unique_ptr<Home[]> homes;
    unsigned home_capacity = 0, home_count = 0;
    std::unique_ptr<Phase[]> phases;
    std::size_t phase_capacity = 0;
    std::vector<ColliderSoa> colliders;
    std::atomic<std::uint64_t> skipped{0}, clamped{0}, syncs{0};
};

// Builds the groups and the layouts from a finalised system (its sets already coloured by
// stage and ordered by colour) and the partition that coloured it.
std::unique_ptr<SolverState> build_solver_state(const PbdSystem& system, const Partition& partition);

// One substep of the colour-parallel solver, through `jobs` when it has more than one thread.
void parallel_substep(SolverState& state, PbdSystem& system, float h, JobSystem* jobs, PbdStats& stats);

// The kernels a system's settings ask for and this processor has.
const Kernels& choose_kernels(const PbdSettings& settings);

}  // namespace cave::pbd_detail
