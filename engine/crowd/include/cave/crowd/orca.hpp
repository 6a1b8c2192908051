#pragma once
// Optimal Reciprocal Collision Avoidance (van den Berg, Guy, Lin, Manocha 2011), written
// from the paper: every neighbour contributes a half-plane of velocities (the agent takes
// half of the avoidance, the neighbour the other half), walls contribute half-planes the
// agent must respect alone, and the new velocity is the one closest to the preferred
// velocity inside all of them and the speed disc (a 2-D linear program solved
// incrementally; when the half-planes leave nothing, the velocity that violates the agent
// constraints least, keeping the walls' as hard limits).
//
// Everything here works in fixed-size arrays: no allocation per agent or per step.
#include <array>
#include <cstddef>

#include "cave/core/math.hpp"

namespace cave::orca {

// The permitted side is to the left of `direction` (a unit vector) through `point`.
// Trivially constructible on purpose: a Problem's fixed array is not cleared per agent.
struct HalfPlane {
    vec2 point;
    vec2 direction;
};

constexpr std::size_t max_half_planes = 48;

class Problem {
public:
    // Walls first (they stay hard when the problem is infeasible), then neighbours.
    void add_wall(vec2 position, float radius, vec2 closest_wall_point, float time_horizon, float time_step);
    void add_neighbour(vec2 position, vec2 velocity, float radius, vec2 other_position, vec2 other_velocity, float other_radius,
                       float time_horizon, float time_step, float responsibility = 0.5f);
    // The velocity within max_speed nearest `preferred` that satisfies every half-plane
    // (or violates the agent ones least).
    vec2 solve(vec2 preferred, float max_speed) const;

    std::size_t size() const { return count_; }
    std::size_t wall_count() const { return walls_; }
    const HalfPlane& operator[](std::size_t i) const { return planes_[i]; }

private:
    void push(const HalfPlane& h);
    std::array<HalfPlane, max_half_planes> planes_;  // only [0, count_) is ever read
    std::size_t count_ = 0;
    std::size_t walls_ = 0;
};

}  // namespace cave::orca
