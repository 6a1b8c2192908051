#include "cave/run/run_prediction.hpp"

#include <stdexcept>

#include "cave/play/training_game.hpp"
#include "cave/training/predicted_effects.hpp"

namespace cave {

std::vector<std::filesystem::path> prediction_model_dirs(const std::filesystem::path& content, const std::string& effect) {
    std::vector<std::filesystem::path> dirs{content / "models" / "prediction" / effect};
    std::error_code ec;
    const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
    if (!ec) dirs.push_back(exe.parent_path().parent_path() / "content" / "models" / "prediction" / effect);
    return dirs;
}

void plan_prediction(const RunOptions& o, RunPlan& plan) {
    if (!plan.training) return;
    TrainingGame& game = *plan.training->game;
    const auto& marked = game.scenario().predicted;
    if (!marked || marked->effects.empty()) return;
    bool on = true;
    if (o.prediction) on = *o.prediction;
    else if (plan.replay) {
        const auto it = plan.recorded.extra.find("prediction");
        on = it == plan.recorded.extra.end() || it->second != "off";
    }
    plan.prediction = on ? "on" : "off";
    if (!on) return;
    TrainingGame::PredictionModels models;
    for (const std::string& effect : marked->effects) {
        const std::vector<std::filesystem::path> dirs = prediction_model_dirs(plan.content, effect);
        std::string looked;
        for (const auto& dir : dirs) {
            if (!std::filesystem::exists(dir / "model.json")) {
                looked += (looked.empty() ? "" : ", ") + dir.string();
                continue;
            }
            auto model = std::make_shared<const predict::TrajectoryModel>(predict::TrajectoryModel::load(dir));
            if (model->config().samples != training::predicted_effect(effect).physics.samples)
                throw std::runtime_error((dir / "model.json").string() + ": samples: the model's tracks are not the " + effect +
                                         " effect's (train it again: cave train-prediction)");
            models[effect] = std::move(model);
            break;
        }
        if (!models.count(effect))
            throw std::runtime_error(game.scenario().file.string() + ": predicted: no trained model for '" + effect + "' (looked in " + looked +
                                     "; cave train-prediction --out DIR makes them, --prediction off runs without)");
    }
    game.set_prediction_models(std::move(models));
}

}  // namespace cave
