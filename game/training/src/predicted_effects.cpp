#include "cave/training/predicted_effects.hpp"

#include <stdexcept>

#include "cave/training/extinguisher.hpp"

namespace cave::training {

PredictedEffect stream_effect() {
    const ExtinguisherSpec water = extinguisher_spec("water-9l");
    PredictedEffect e;
    e.name = "stream";
    e.physics.dt = 0.01f;  // the session's fixed step
    e.physics.samples = static_cast<std::size_t>(water.particle_lifetime_s / e.physics.dt + 0.5f);
    e.physics.drag_per_s = water.drag_per_s;
    e.physics.gravity = 9.81f * water.gravity_scale;
    e.train_speed_lo = 0.35f * water.muzzle_speed, e.train_speed_hi = 1.3f * water.muzzle_speed;
    e.test_speed_lo = 0.55f * water.muzzle_speed, e.test_speed_hi = 1.1f * water.muzzle_speed;
    e.cone = 0.1f;
    return e;
}

bool stream_model_fits(const ExtinguisherSpec& spec) {
    const ExtinguisherSpec water = extinguisher_spec("water-9l");
    return spec.drag_per_s == water.drag_per_s && spec.gravity_scale == water.gravity_scale && spec.muzzle_speed == water.muzzle_speed &&
           spec.particle_lifetime_s == water.particle_lifetime_s && spec.cone_half_angle_deg == water.cone_half_angle_deg;
}

PredictedEffect flare_effect() {
    PredictedEffect e;
    e.name = "flare";
    e.physics.dt = 0.01f;
    e.physics.samples = 150;  // 1.5 s: the droplets burn out
    e.physics.drag_per_s = 1.5f;  // mm-sized droplets
    e.physics.floor_below = 0.97f;  // the kitchen's pan rim over its floor (content/scenarios/kitchen.json)
    e.physics.restitution = 0.3f, e.physics.friction = 0.7f;
    e.train_speed_lo = 1.0f, e.train_speed_hi = 7.0f;
    e.test_speed_lo = 2.0f, e.test_speed_hi = 6.0f;
    e.cone = 0.4f;
    return e;
}

std::vector<std::string> predicted_effect_names() { return {"stream", "flare"}; }

PredictedEffect predicted_effect(const std::string& name) {
    if (name == "stream") return stream_effect();
    if (name == "flare") return flare_effect();
    throw std::invalid_argument("no predicted effect '" + name + "' (there are: stream, flare)");
}

std::vector<predict::Track> training_tracks(const PredictedEffect& effect) {
    std::vector<predict::Track> tracks;
    for (const vec3& d : predict::sphere_directions(effect.directions))
        for (std::size_t m = 0; m < effect.magnitudes; ++m) {
            const float speed = effect.train_speed_lo + (effect.train_speed_hi - effect.train_speed_lo) * static_cast<float>(m) /
                                                            static_cast<float>(effect.magnitudes > 1 ? effect.magnitudes - 1 : 1);
            tracks.push_back(predict::simulate_track(effect.physics, d * speed));
        }
    return tracks;
}

predict::TrajectoryModelConfig model_config(const PredictedEffect& effect) {
    predict::TrajectoryModelConfig c;
    c.samples = effect.physics.samples;
    c.matched = effect.physics.samples / 10;  // the paper's first 10 %
    return c;
}

}  // namespace cave::training
