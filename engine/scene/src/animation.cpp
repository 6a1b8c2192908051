#include "cave/scene/animation.hpp"

#include <algorithm>
#include <cmath>

#include "cave/scene/components.hpp"
#include "cave/scene/transform.hpp"

namespace cave {

namespace {

quat to_quat(vec4 v) { return quat(v.w, v.x, v.y, v.z); }
vec4 from_quat(quat q) { return vec4(q.x, q.y, q.z, q.w); }

vec4 normalise_if_rotation(vec4 v, AnimationPath path) {
    if (path != AnimationPath::rotation) return v;
    const float len = glm::length(v);
    return len > 0.0f ? v / len : vec4(0, 0, 0, 1);
}

}  // namespace

vec4 sample(const AnimationSampler& s, AnimationPath path, float t) {
    const std::size_t keys = s.times.size();
    if (keys == 0) return path == AnimationPath::scale ? vec4(1) : vec4(0, 0, 0, path == AnimationPath::rotation ? 1 : 0);
    const bool cubic = s.interpolation == Interpolation::cubic_spline;
    auto value = [&](std::size_t k) { return cubic ? s.values[3 * k + 1] : s.values[k]; };

    if (t <= s.times.front() || keys == 1) return normalise_if_rotation(value(0), path);
    if (t >= s.times.back()) return normalise_if_rotation(value(keys - 1), path);

    // Last key with time <= t.
    const auto upper = std::upper_bound(s.times.begin(), s.times.end(), t);
    const auto k = static_cast<std::size_t>(upper - s.times.begin()) - 1;
    const float t0 = s.times[k], t1 = s.times[k + 1];
    const float delta = t1 - t0;
    const float u = (t - t0) / delta;

    switch (s.interpolation) {
        case Interpolation::step: return normalise_if_rotation(value(k), path);
        case Interpolation::linear:
            if (path == AnimationPath::rotation) {
                return from_quat(glm::normalize(glm::slerp(to_quat(value(k)), to_quat(value(k + 1)), u)));
            }
            return glm::mix(value(k), value(k + 1), u);
        case Interpolation::cubic_spline: {
            // glTF 2.0 spec, Appendix C: p(u) = h00 p0 + h10 m0 + h01 p1 + h11 m1 with
            // m0 = delta * out-tangent(k), m1 = delta * in-tangent(k+1).
            const vec4 p0 = s.values[3 * k + 1];
            const vec4 m0 = delta * s.values[3 * k + 2];
            const vec4 p1 = s.values[3 * (k + 1) + 1];
            const vec4 m1 = delta * s.values[3 * (k + 1)];
            const float u2 = u * u, u3 = u2 * u;
            const vec4 p = (2 * u3 - 3 * u2 + 1) * p0 + (u3 - 2 * u2 + u) * m0 + (-2 * u3 + 3 * u2) * p1 + (u3 - u2) * m1;
            return normalise_if_rotation(p, path);
        }
    }
    return value(k);
}

void apply_clip(World& world, const AnimationClip& clip, const std::vector<Entity>& node_entities, float t) {
    for (const auto& channel : clip.channels) {
        if (channel.target_node < 0 || static_cast<std::size_t>(channel.target_node) >= node_entities.size()) continue;
        auto* transform = world.try_get<Transform>(node_entities[static_cast<std::size_t>(channel.target_node)]);
        if (!transform) continue;  // the node's entity was destroyed: nothing to animate
        const vec4 v = sample(clip.samplers[static_cast<std::size_t>(channel.sampler)], channel.path, t);
        switch (channel.path) {
            case AnimationPath::translation: transform->set_position(vec3(v)); break;
            case AnimationPath::rotation: transform->set_rotation(to_quat(v)); break;
            case AnimationPath::scale: transform->set_scale(vec3(v)); break;
        }
    }
}

void update_animators(World& world, const AssetStore& assets, float dt) {
    world.view<Animator>().each([&](Animator& a) {
        if (!a.playing || !a.clip.valid()) return;
        const AnimationClip& clip = assets.get(a.clip);
        a.time += dt * a.speed;
        if (clip.duration > 0.0f) {
            if (a.loop) {
                a.time = std::fmod(a.time, clip.duration);
                if (a.time < 0.0f) a.time += clip.duration;
            } else {
                a.time = std::clamp(a.time, 0.0f, clip.duration);
            }
        }
        apply_clip(world, clip, a.node_entities, a.time);
    });
}

}  // namespace cave
