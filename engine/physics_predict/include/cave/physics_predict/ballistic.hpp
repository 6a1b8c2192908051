#pragma once
// The particles the prediction learns: points thrown with a velocity, under (scaled)
// gravity and linear air drag, integrated as the game's spray integrates them (semi-
// implicit Euler, drag as exp(-k dt) per step), optionally bouncing off a floor. One
// track: the positions every step from the start, relative to where it began.
#include <cstddef>
#include <vector>

#include "cave/core/math.hpp"

namespace cave::predict {

struct BallisticEffect {
    float dt = 0.01f;  // s per sample (the session's fixed step)
    std::size_t samples = 160;  // a track's length
    float gravity = 9.81f;  // m/s^2, down (-y)
    float drag_per_s = 2.0f;
    // A floor this far below the start (m, > 0), which particles bounce off with
    // `restitution` of their normal speed and `friction` of their tangential one kept;
    // none when <= 0 (the particle flies on).
    float floor_below = 0.0f;
    float restitution = 0.3f, friction = 0.7f;
};

using Track = std::vector<vec3>;

// One particle's track, from velocity v0.
Track simulate_track(const BallisticEffect& effect, vec3 v0);

// One particle one step, relative to where the track began (`keep` = exp(-drag dt)): what
// simulate_track does per sample, for an effect that keeps its particles itself.
void advance_particle(const BallisticEffect& effect, float keep, vec3& p, vec3& v);

// Advances particles by one step in place (what the full simulation does per frame).
void step_particles(const BallisticEffect& effect, std::vector<vec3>& position, std::vector<vec3>& velocity);

// `n` directions spread evenly over the sphere (a Fibonacci lattice): the paper's
// "directions on a sphere" for the training impulses.
std::vector<vec3> sphere_directions(std::size_t n);

}  // namespace cave::predict
