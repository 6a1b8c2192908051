#pragma once
// The particle effects physics prediction serves (engine/physics_predict, after Dupre,
// Argyriou and Greenhill; docs/physics.md): the water extinguisher's stream -- the
// paper's "waterfall" -- and the burning oil droplets a flare-up throws -- its
// "explosion". Each is the game's own integration of its particles (AgentSpray's drag and
// gravity, the droplets bouncing on the kitchen floor), the grid of impulses the model is
// trained on, and the events `cave predict-check` tests it on (not in the grid).
#include <string>
#include <vector>

#include "cave/physics_predict/ballistic.hpp"
#include "cave/physics_predict/trajectory_model.hpp"
#include "cave/training/extinguisher.hpp"

namespace cave::training {

struct PredictedEffect {
    std::string name;  // "stream", "flare"
    predict::BallisticEffect physics;
    // Training: directions on a sphere x magnitudes in [speed_lo, speed_hi] (m/s).
    std::size_t directions = 64, magnitudes = 6;
    float train_speed_lo = 0, train_speed_hi = 0;
    // Testing: events whose particles leave in a cone (radians, about) at speeds in [lo, hi].
    float test_speed_lo = 0, test_speed_hi = 0, cone = 0.1f;
};

PredictedEffect stream_effect();  // water-9l's stream (extinguisher.cpp's spec)
// Whether an extinguisher's spray flies as the stream effect's particles do (water-9l and
// foam-9l): the only sprays its model may predict.
bool stream_model_fits(const ExtinguisherSpec& spec);
PredictedEffect flare_effect();  // the droplets of burning oil water throws out of a pan
std::vector<std::string> predicted_effect_names();
PredictedEffect predicted_effect(const std::string& name);  // throws std::invalid_argument

std::vector<predict::Track> training_tracks(const PredictedEffect& effect);
predict::TrajectoryModelConfig model_config(const PredictedEffect& effect);

}  // namespace cave::training
