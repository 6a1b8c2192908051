#pragma once
// A desktop player's settings, kept between sessions in the user's config folder
// ($XDG_CONFIG_HOME/cave, else ~/.config/cave):
//
//   input.json    {"keys": {"Interact": "F", "MoveY": ["W", "S"]}, "mouse_sensitivity": 1.2, "invert_y": false}
//                 over the action map (content/input/default.json): each named action's
//                 keyboard bindings replaced by these keys (an axis: positive, negative), the
//                 mouse-look axes' scale times the sensitivity, their vertical sense flipped
//   desktop.json  {"fov_deg": 70, "volume": 0.8, "fullscreen": false}
//
// A bad file is reported (file and field) and ignored: its settings are the defaults. The
// controls, the field of view and the display mode take effect when a session starts;
// the volume at once (the audio buses).
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "cave/input/action_map.hpp"

namespace cave {

struct DesktopSettings {
    std::map<std::string, std::vector<std::string>> keys;  // action -> keyboard key names
    float mouse_sensitivity = 1.0f;
    bool invert_y = false;  // flips the action map's vertical mouse-look
    std::optional<float> fov_deg;  // horizontal, on a one-screen desktop display; none: the display's
    float volume = 1.0f;  // every audio bus
    bool fullscreen = false;

    friend bool operator==(const DesktopSettings&, const DesktopSettings&) = default;
};

// The actions a player may rebind, in the order a settings page lists them, with what they
// do in words ("MoveY" has two rows: forward and back).
struct RebindableKey {
    const char* action;
    int index;  // 0: a button's key or an axis's positive key; 1: an axis's negative key
    const char* label;
};
const std::vector<RebindableKey>& rebindable_keys();

// $XDG_CONFIG_HOME/cave, else $HOME/.config/cave (empty when neither is set).
std::filesystem::path user_config_dir();

// Reads both files from `dir` (missing ones: defaults). A file that is bad -- unreadable
// JSON, an unknown member, an action `base` lacks, a key the keyboard does not have -- adds
// a message naming it and its field to `problems` and leaves its settings at the defaults.
DesktopSettings load_desktop_settings(const std::filesystem::path& dir, const ActionMapConfig& base, std::vector<std::string>& problems);
// Writes both files (the folder made if need be; each written whole, then renamed in place).
void save_desktop_settings(const std::filesystem::path& dir, const DesktopSettings& settings);

// `base` with the settings' keys and mouse applied.
ActionMapConfig apply_input_settings(ActionMapConfig base, const DesktopSettings& settings);
// The keyboard keys `map` binds action `action` to now (an axis: positive, negative).
std::vector<std::string> keyboard_keys(const ActionMapConfig& map, const std::string& action);
// The input part (keys, mouse) as input.json holds it, and read back (ConfigError naming
// the document and field): a session with such settings keeps them in its recording's
// metadata, and its replay applies them again, so it binds as the session did.
Json input_settings_json(const DesktopSettings& settings);
DesktopSettings parse_input_settings(const JsonDocument& doc, const ActionMapConfig& base);

}  // namespace cave
