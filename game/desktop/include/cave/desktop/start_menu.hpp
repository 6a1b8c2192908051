#pragma once
// The start menu: the scenarios (their titles and descriptions, from the content folder's
// scenario files), the input to play with (keyboard and mouse; a gamepad or the Wii remote
// when one is there), the settings page, Start and Quit.
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "cave/desktop/menu_window.hpp"
#include "cave/play/desktop_settings.hpp"

namespace cave {

struct ScenarioEntry {
    std::string name, title, description;
};
// content/scenarios/*.json by name; a file that does not load is left out with a warning.
std::vector<ScenarioEntry> list_scenarios(const std::filesystem::path& content);

struct InputChoice {
    std::string device;  // keyboard, gamepad.0, wiimote.0
    std::string label;
};

struct StartChoice {
    std::string scenario;
    std::string input = "keyboard";
};

struct StartMenuSetup {
    std::vector<ScenarioEntry> scenarios;
    std::vector<InputChoice> inputs;  // what is there now
    std::shared_ptr<DesktopSettings> settings;
    std::filesystem::path settings_dir;
    ActionMapConfig base_actions;
    std::string selected;  // the scenario chosen last time, if any
};

// Runs the menu in `window` until Start (the choice) or Quit / the window closed (none).
std::optional<StartChoice> run_start_menu(MenuWindow& window, const StartMenuSetup& setup);

}  // namespace cave
