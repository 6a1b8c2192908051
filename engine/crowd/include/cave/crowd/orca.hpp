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
#include <algorithm>
#include <array>
#include <cstddef>
#include <cstring>
#include <span>

#include "cave/core/math.hpp"

namespace cave::orca {

// The permitted side is to the left of `direction` (a unit vector) through `point`.
// Trivially constructible on purpose: a Problem's fixed array is not cleared per agent.
struct HalfPlane {
    vec2 point;
    vec2 direction;
};

constexpr std::size_t max_half_planes = 48;

// The neighbours an agent avoids, as columns: what Problem::add_neighbours reads four at a
// time (and what other per-neighbour rules can read the same way).
class Others {
public:
    static constexpr std::size_t capacity = 32;
    using Column = std::array<float, capacity + 3>;

    void clear() { count_ = 0; }
    void add(vec2 position, vec2 velocity, float body_radius) {
        if (count_ == capacity) return;
        // Each value goes into the three slots after it too: the entries past the last one
        // repeat it, so four at a time can be read from any entry without a check.
        fill(x_, position.x);
        fill(y_, position.y);
        fill(vx_, velocity.x);
        fill(vy_, velocity.y);
        fill(radius_, body_radius);
        ++count_;
    }
    std::size_t size() const { return count_; }
    // [0, size()) of a column are the neighbours (the rest repeats the last one).
    const Column& x() const { return x_; }
    const Column& y() const { return y_; }
    const Column& vx() const { return vx_; }
    const Column& vy() const { return vy_; }
    const Column& radius() const { return radius_; }

    // `Lanes` (up to four floats) from entry `first` < size() of a column; past the end, the
    // last entry again.
    template <class Lanes>
    Lanes lanes_of(const Column& column, std::size_t first) const {
        static_assert(sizeof(Lanes) <= pad * sizeof(float));
        Lanes v;
        std::memcpy(&v, &column[first], sizeof v);
        return v;
    }

private:
    static constexpr std::size_t pad = 4;
    void fill(Column& column, float value) {
        for (std::size_t l = 0; l < pad; ++l) column[count_ + l] = value;
    }
    Column x_, y_, vx_, vy_, radius_;  // [0, count_), then copies of the last entry
    std::size_t count_ = 0;
};

class Problem {
public:
    // Walls first (they stay hard when the problem is infeasible), then neighbours.
    void add_wall(vec2 position, float radius, vec2 closest_wall_point, float time_horizon, float time_step);
    void add_neighbour(vec2 position, vec2 velocity, float radius, vec2 other_position, vec2 other_velocity, float other_radius, float time_horizon,
                       float time_step, float responsibility = 0.5f);
    // add_neighbour for each of the others, in order (the same half-planes, bit for bit),
    // computed four at a time without a branch per neighbour: which side of the velocity
    // obstacle a neighbour's plane lies on is a coin toss in a crowd, and the mispredicted
    // branches were most of what one add_neighbour cost.
    void add_neighbours(vec2 position, vec2 velocity, float radius, const Others& others, float time_horizon, float time_step,
                        float responsibility = 0.5f);
    // The velocity within max_speed nearest `preferred` that satisfies every half-plane
    // (or violates the agent ones least).
    vec2 solve(vec2 preferred, float max_speed) const;

    std::size_t size() const { return count_; }
    std::size_t wall_count() const { return walls_; }
    const HalfPlane& operator[](std::size_t i) const { return planes_[i]; }

private:
    void push(const HalfPlane& h);
    std::array<HalfPlane, max_half_planes + 1> planes_;  // only [0, count_) is ever read; one spare
    std::size_t count_ = 0;
    std::size_t walls_ = 0;
};

}  // namespace cave::orca
