#pragma once
// Soft bodies as an engine system: a SoftBody component owns a PBD system (particles,
// constraints, colliders, settings); the fixed-step system advances every soft body by
// the schedule's step, in parallel through the world's JobSystem. What the body looks like
// is the renderer's side: `surface` lists the particle triangles a mesh is made from.
#include <memory>
#include <vector>

#include "cave/ecs/schedule.hpp"
#include "cave/physics/pbd.hpp"

namespace cave {

struct SoftBody {
    std::shared_ptr<PbdSystem> system;
    std::vector<std::uint32_t> surface;  // particle triangles (3 per) for drawing
    PbdSolver solver = PbdSolver::colour_parallel;
    PbdStats warned;  // what the system has warned of so far (it warns at 1, 10, 100, ... of each)
};

// Adds "physics.pbd" to the fixed update: each SoftBody steps by the fixed step. Abuse is
// survived (degenerate constraints skipped, speeds bounded) and warned of in the log, at
// the first occurrence and each tenfold after it.
void add_soft_body_systems(Schedule& schedule);

// FNV-1a over every soft body's particle state, in entity order, for state hashes.
std::uint64_t hash_soft_bodies(World& world);

}  // namespace cave
