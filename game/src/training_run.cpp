#include "training_run.hpp"

#include <algorithm>
#include <vector>

#include "bot_devices.hpp"
#include "instructor_keys.hpp"
#include "trainee_bot.hpp"
#include "training_game.hpp"

namespace cave {

namespace {
std::string known_scenarios(const std::filesystem::path& content) {
    std::vector<std::string> found;
    std::error_code ec;
    for (const auto& f : std::filesystem::directory_iterator(content / "scenarios", ec))
        if (f.path().extension() == ".json") found.push_back(f.path().stem().string());
    std::sort(found.begin(), found.end());  // the directory's order is the file system's
    std::string names;
    for (const std::string& n : found) names += (names.empty() ? "" : ", ") + n;
    return names.empty() ? "none" : names;
}
}  // namespace

std::optional<std::string> training_scenario(const cli::Args& args, const std::filesystem::path& content, const std::string& recorded_scenario) {
    if (const auto named = args.value("scenario")) {
        if (std::filesystem::exists(training::scenario_file(content, *named))) return *named;
        if (args.value("record") && !args.value("bot")) return std::nullopt;  // a label for a recording of the demo scene
        throw cli::UsageError("--scenario: no scenario '" + *named + "' in " + (content / "scenarios").string() + " (there are: " + known_scenarios(content) + ")");
    }
    if (args.value("bot")) throw cli::UsageError("--bot plays a scenario: give --scenario NAME (there are: " + known_scenarios(content) + ")");
    if (!recorded_scenario.empty() && std::filesystem::exists(training::scenario_file(content, recorded_scenario))) return recorded_scenario;
    return std::nullopt;
}

std::filesystem::path default_training_display(const std::filesystem::path& content, bool window) {
    return content / "displays" / (window ? "desktop.json" : "kassel-cave.json");
}

TrainingSetup setup_training(const std::string& scenario, const cli::Args& args, const std::filesystem::path& content, SessionConfig& config) {
    TrainingSetup s;
    s.scenario = scenario;
    s.game = make_training_game(content, scenario, config.seed);
    if (!args.value("scene")) config.scene = s.game->scenario().scene;
    config.banner = false;
    // The game ends it sooner. A live session's recording says how long it ran (its step log).
    if (!args.value("seconds") && !args.value("frames") && !config.replay_options.steps) config.seconds = s.game->scenario().time_limit_s + 1.0;
    if (const auto profile = args.value("bot")) {
        if (config.replay) throw cli::UsageError("--bot plays the scenario itself; leave out --replay");
        if (args.flag("window")) throw cli::UsageError("--bot runs headless on the session clock; leave out --window");
        try {
            s.bot = std::make_shared<TraineeBot>(parse_bot_profile(*profile), bot_remote_position(content));
        } catch (const std::invalid_argument& e) {
            throw cli::UsageError(std::string("--bot: ") + e.what());
        }
        s.game->attach_bot(s.bot);
        const std::shared_ptr<const TraineeBot> bot = s.bot;
        const std::uint64_t seed = config.seed;
        std::vector<ScriptedKey> keys;
        if (const auto script = args.value("instructor")) {
            try {
                keys = parse_key_script(*script);
            } catch (const std::invalid_argument& e) {
                throw cli::UsageError(std::string("--instructor: ") + e.what());
            }
        }
        config.simulated_devices = [bot, content, seed, keys] {
            auto devices = make_bot_devices(bot, content, seed);
            if (!keys.empty()) devices.push_back(make_scripted_keyboard(keys));
            return devices;
        };
    } else if (args.value("instructor")) {
        throw cli::UsageError("--instructor scripts the instructor's keys for a --bot session (live: press them; replayed: they are in the recording)");
    }
    config.game = s.game;
    return s;
}

}  // namespace cave
