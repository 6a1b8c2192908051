#pragma once
// The physics prediction's models for a training session (docs/physics.md, "Predicted
// particles in a session"): the effects the scenario marks "predicted", loaded from the
// content folder's models/prediction/EFFECT or, where it has none, the build's
// (build/content/models/prediction, trained by `cave train-prediction`).
#include <filesystem>
#include <vector>

#include "cave/run/run_options.hpp"
#include "cave/run/run_plan.hpp"

namespace cave {

// Where an effect's model is looked for, first to last.
std::vector<std::filesystem::path> prediction_model_dirs(const std::filesystem::path& content, const std::string& effect);

// Sets plan.prediction and hands the game its models. --prediction wins; a replay does as
// its recording did; else on. Throws std::runtime_error naming where it looked when a
// marked effect has no trained model (and saying --prediction off runs without).
void plan_prediction(const RunOptions& options, RunPlan& plan);

}  // namespace cave
