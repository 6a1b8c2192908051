#pragma once
// Picking a particle with a ray and dragging it: the mouse on a desktop, the
// extinguisher's aim ray in the CAVE. The held particle is made kinematic (inverse mass 0,
// as in Mueller et al.'s demos) and follows the ray at the distance it was picked at; the
// constraints pull the rest of the body after it. Releasing gives its mass back. Both CPU
// solvers read the particles each step, so a grab needs nothing else (the Vulkan solver
// needs upload() after grab and release, and each drag).
#include <cstdint>
#include <optional>

#include "cave/ecs/world.hpp"
#include "cave/physics/pbd.hpp"

namespace cave {

struct ParticlePick {
    std::uint32_t particle = 0;
    float distance = 0;  // along the ray, m
};

// The movable particle within `radius` of the ray nearest to its origin (ties: the lowest
// index), ahead of it and no further than `max_distance`; `direction` need not be unit.
std::optional<ParticlePick> pick_particle(const Particles& particles, vec3 origin, vec3 direction, float radius, float max_distance = 100.0f);

class ParticleGrab {
public:
    // Picks and holds a particle; false (holding nothing) when the ray meets none.
    bool grab(PbdSystem& system, vec3 origin, vec3 direction, float radius);
    // Puts the held particle on the ray at its grab distance.
    void drag(PbdSystem& system, vec3 origin, vec3 direction) const;
    void release(PbdSystem& system);
    bool holding() const { return held_.has_value(); }
    std::uint32_t particle() const { return held_ ? held_->particle : 0; }

private:
    std::optional<ParticlePick> held_;
    float inverse_mass_ = 0;
};

// One grab across a world's soft bodies, driven once per fixed step by a ray and a button:
// pressed, it picks the nearest particle of any body; held, it drags; let go, it releases.
struct SoftBodyGrab {
    float radius = 0.12f;  // how near the ray a particle must be, m
    Entity body;
    ParticleGrab grab;
};
void update_soft_body_grab(World& world, SoftBodyGrab& state, vec3 origin, vec3 direction, bool held);

}  // namespace cave
