#include "cave/physics_predict/ballistic.hpp"

#include <cmath>

namespace cave::predict {

namespace {

void advance(const BallisticEffect& e, float keep, vec3& p, vec3& v) {
    v = v * keep + vec3(0.0f, -e.gravity * e.dt, 0.0f);
    p += v * e.dt;
    if (e.floor_below > 0.0f && p.y < -e.floor_below) {
        p.y = -e.floor_below;
        if (v.y < 0.0f) v.y = -v.y * e.restitution;
        v.x *= e.friction, v.z *= e.friction;
    }
}

}  // namespace

void advance_particle(const BallisticEffect& effect, float keep, vec3& p, vec3& v) { advance(effect, keep, p, v); }

Track simulate_track(const BallisticEffect& effect, vec3 v0) {
    Track track;
    track.reserve(effect.samples);
    const float keep = std::exp(-effect.drag_per_s * effect.dt);
    vec3 p(0.0f), v = v0;
    for (std::size_t i = 0; i < effect.samples; ++i) {
        track.push_back(p);
        advance(effect, keep, p, v);
    }
    return track;
}

void step_particles(const BallisticEffect& effect, std::vector<vec3>& position, std::vector<vec3>& velocity) {
    const float keep = std::exp(-effect.drag_per_s * effect.dt);
    for (std::size_t i = 0; i < position.size(); ++i) advance(effect, keep, position[i], velocity[i]);
}

std::vector<vec3> sphere_directions(std::size_t n) {
    std::vector<vec3> out;
    const double golden = M_PI * (3.0 - std::sqrt(5.0));
    for (std::size_t i = 0; i < n; ++i) {
        const double y = 1.0 - 2.0 * (static_cast<double>(i) + 0.5) / static_cast<double>(n);
        const double r = std::sqrt(std::max(0.0, 1.0 - y * y));
        const double a = golden * static_cast<double>(i);
        out.emplace_back(static_cast<float>(r * std::cos(a)), static_cast<float>(y), static_cast<float>(r * std::sin(a)));
    }
    return out;
}

}  // namespace cave::predict
