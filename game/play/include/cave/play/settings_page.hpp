#pragma once
// The desktop's settings page, drawn with Dear ImGui inside the current window (the pause
// menu's, the start menu's): the mouse's sensitivity and vertical sense, the field of
// view, the volume, full screen, and the keys, each changeable (click, then press the new
// key; Esc cancels). Every change is saved at once to the user's config folder
// (desktop_settings.hpp); a save that fails is shown on the page.
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "cave/input/action_map.hpp"
#include "cave/play/desktop_settings.hpp"

namespace cave {

struct UiInput;

class SettingsPage {
public:
    SettingsPage(std::shared_ptr<DesktopSettings> settings, std::filesystem::path dir, ActionMapConfig base);
    // Draws the page; false once its Back button is pressed.
    bool draw(const UiInput* input, float scale);
    // The key being waited for, by its row's label ("Walk forward"); empty when none.
    std::string waiting_for() const;
    const std::string& save_error() const { return save_error_; }

private:
    void save();
    void capture_key(const UiInput* input);

    std::shared_ptr<DesktopSettings> settings_;
    std::filesystem::path dir_;
    ActionMapConfig base_;
    std::optional<std::size_t> capturing_;  // a row of rebindable_keys()
    std::vector<std::string> held_when_asked_;
    std::string save_error_;
};

}  // namespace cave
