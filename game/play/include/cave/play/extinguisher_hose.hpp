#pragma once
// The extinguisher's hose as a Position Based Dynamics rope (engine/physics): a chain of
// particles from the extinguisher's body to the nozzle, both ends moved by the game (the
// body hangs from the trainee's other hand, the nozzle is where the aim ray starts), the
// rest hanging under gravity, stretch-limited to its length and stiffened against bending
// by links over every second particle, resting on the floor.
#include <span>

#include "cave/core/math.hpp"
#include "cave/physics/pbd.hpp"

namespace cave {

class ExtinguisherHose {
public:
    static constexpr std::uint32_t segments = 12;
    ExtinguisherHose(vec3 body, vec3 nozzle, float length = 0.75f);
    // One fixed step: the ends where the hands are, the rest simulated.
    void step(vec3 body, vec3 nozzle, float floor_y);
    std::span<const vec3> points() const { return pbd_.particles.position; }
    float length() const { return length_; }
    std::uint64_t state_hash() const { return pbd_.state_hash(); }

private:
    PbdSystem pbd_;
    float length_;
};

}  // namespace cave
