#pragma once
// `cave run --scenario NAME`: the training game's part of the plan -- the scenario (named,
// or the one a replayed recording was made in), its scene and defaults (the Kassel CAVE,
// every 10th frame written, the scenario's time limit; the game ends the session itself
// when the fire is out or the agent spent) and a scripted trainee on simulated devices
// (--bot). The report afterwards is run_report.hpp's.
#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include "cave/run/run_options.hpp"
#include "cave/session/session_config.hpp"

namespace cave {

class TrainingGame;
class TraineeBot;

struct TrainingSetup {
    std::shared_ptr<TrainingGame> game;
    std::shared_ptr<TraineeBot> bot;
    std::string scenario;
};

// The scenario a run plays: --scenario, else the recording's when it names one that is
// here; none for the demo scene. Throws cli::UsageError for an unknown --scenario (unless
// it only labels a --record of the demo scene).
std::optional<std::string> training_scenario(const RunOptions& options, const std::filesystem::path& content, const std::string& recorded_scenario);
// Loads the scenario (ConfigError names the file and field) and sets the session up for it:
// its scene (unless --scene), its length (unless given, or a replay's step log says), the
// game, and with --bot the scripted trainee's devices as the session's input.
TrainingSetup setup_training(const std::string& scenario, const RunOptions& options, const std::filesystem::path& content, bool replay_has_step_log,
                             SessionConfig& config);
// The display a scenario run shows by default: the Kassel CAVE headless, the desktop in a window.
std::filesystem::path default_training_display(const std::filesystem::path& content, bool window);

}  // namespace cave
