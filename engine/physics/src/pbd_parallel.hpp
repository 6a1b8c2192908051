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

struct Group {
    std::uint32_t first_particle = 0, end_particle = 0;
    Range stretch, bending, volume;  // into ConstraintLayout::colours
    std::uint64_t cost = 0;          // particles + weighted constraints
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
    alignas(64) std::atomic<std::uint32_t> next_whole{0};
    std::unique_ptr<Phase[]> phases;
    std::size_t phase_capacity = 0;
    std::vector<ColliderSoa> colliders;
    std::atomic<std::uint64_t> skipped{0}, clamped{0}, syncs{0};
};

// Builds the groups and the layouts from a finalised system (its sets already coloured and
// ordered by colour).
std::unique_ptr<SolverState> build_solver_state(const PbdSystem& system);

// One substep of the colour-parallel solver, through `jobs` when it has more than one thread.
void parallel_substep(SolverState& state, PbdSystem& system, float h, JobSystem* jobs, PbdStats& stats);

// The kernels a system's settings ask for and this processor has.
const Kernels& choose_kernels(const PbdSettings& settings);

}  // namespace cave::pbd_detail
