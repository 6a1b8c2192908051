#include "cave/play/desktop_settings.hpp"

#include <algorithm>
#include <cstdlib>
#include <fstream>

#include "cave/glfw_input/glfw_devices.hpp"

namespace cave {

namespace {

constexpr const char* input_file = "input.json";
constexpr const char* desktop_file = "desktop.json";

bool is_keyboard(const std::string& channel) { return channel.rfind("keyboard.", 0) == 0; }

bool known_key(const std::string& name) {
    const auto& names = keyboard_key_names();
    return std::find(names.begin(), names.end(), name) != names.end();
}

AxisConfig* find_axis(ActionMapConfig& map, const std::string& name) {
    for (AxisConfig& a : map.axes)
        if (a.name == name) return &a;
    return nullptr;
}
ButtonConfig* find_button(ActionMapConfig& map, const std::string& name) {
    for (ButtonConfig& b : map.buttons)
        if (b.name == name) return &b;
    return nullptr;
}

void read_input_settings(const JsonDocument& doc, const ActionMapConfig& base, DesktopSettings& s) {
    const ConfigNode root(doc);
    root.expect_object();
    root.expect_only({"description", "keys", "mouse_sensitivity", "invert_y"});
    ActionMapConfig map = base;
    if (const auto keys = root.find("keys")) {
        keys->expect_object();
        for (const std::string& action : keys->keys()) {
            const ConfigNode node = (*keys)[action];
            const bool axis = find_axis(map, action) != nullptr;
            if (!axis && !find_button(map, action)) node.fail("no such action in the action map");
            std::vector<std::string> names;
            if (node.is_string()) names.push_back(node.as_string());
            else
                for (const ConfigNode& k : node.elements()) names.push_back(k.as_string());
            if (names.empty() || names.size() > (axis ? 2u : 4u))
                node.fail(axis ? "expected a key, or [positive, negative] keys" : "expected a key, or up to 4 keys");
            for (const std::string& k : names)
                if (!known_key(k)) node.fail("no key named \"" + k + "\" (the keyboard's names: A..Z, 0..9, Space, Enter, Left, F1, ...)");
            s.keys[action] = names;
        }
    }
    s.mouse_sensitivity = root.get_or("mouse_sensitivity", 1.0f);
    if (!(s.mouse_sensitivity >= 0.05f && s.mouse_sensitivity <= 20.0f)) root["mouse_sensitivity"].fail("expected a factor from 0.05 to 20");
    s.invert_y = root.get_or("invert_y", false);
}

void read_desktop_file(const std::filesystem::path& file, DesktopSettings& s) {
    const JsonDocument doc = load_json_file(file);
    const ConfigNode root(doc);
    root.expect_object();
    root.expect_only({"description", "fov_deg", "volume", "fullscreen"});
    if (const auto fov = root.find("fov_deg")) {
        s.fov_deg = fov->as_float();
        if (!(*s.fov_deg >= 20.0f && *s.fov_deg <= 120.0f)) fov->fail("expected a horizontal field of view from 20 to 120 degrees");
    }
    s.volume = root.get_or("volume", 1.0f);
    if (!(s.volume >= 0.0f && s.volume <= 1.0f)) root["volume"].fail("expected a volume from 0 to 1");
    s.fullscreen = root.get_or("fullscreen", false);
}

// Writes `text` to `file` whole: a temporary beside it, renamed over it.
void write_whole(const std::filesystem::path& file, const std::string& text) {
    const std::filesystem::path temporary = file.string() + ".tmp";
    {
        std::ofstream out(temporary, std::ios::trunc);
        out << text;
        if (!out) throw std::runtime_error("cannot write " + temporary.string());
    }
    std::filesystem::rename(temporary, file);
}

}  // namespace

const std::vector<RebindableKey>& rebindable_keys() {
    static const std::vector<RebindableKey> keys = {
        {"MoveY", 0, "Walk forward"},
        {"MoveY", 1, "Walk back"},
        {"MoveX", 0, "Turn right"},
        {"MoveX", 1, "Turn left"},
        {"Interact", 0, "Open, take, use"},
        {"PullPin", 0, "Pull the pin"},
        {"Spray", 0, "Squeeze the lever"},
        {"LadderExtend", 0, "Extend the ladder"},
        {"LadderRetract", 0, "Retract the ladder"},
    };
    return keys;
}

std::filesystem::path user_config_dir() {
    if (const char* xdg = std::getenv("XDG_CONFIG_HOME"); xdg && *xdg) return std::filesystem::path(xdg) / "cave";
    if (const char* home = std::getenv("HOME"); home && *home) return std::filesystem::path(home) / ".config" / "cave";
    return {};
}

DesktopSettings load_desktop_settings(const std::filesystem::path& dir, const ActionMapConfig& base, std::vector<std::string>& problems) {
    DesktopSettings s;
    if (dir.empty()) return s;
    const auto read = [&](const char* name, auto&& reader) {
        const std::filesystem::path file = dir / name;
        std::error_code ec;
        if (!std::filesystem::exists(file, ec)) return;
        DesktopSettings attempt = s;
        try {
            reader(file, attempt);
            s = attempt;
        } catch (const std::exception& e) {
            problems.push_back(std::string(e.what()) + " -- the file is ignored, its settings are the defaults");
        }
    };
    read(input_file, [&](const std::filesystem::path& f, DesktopSettings& into) { read_input_settings(load_json_file(f), base, into); });
    read(desktop_file, [&](const std::filesystem::path& f, DesktopSettings& into) { read_desktop_file(f, into); });
    return s;
}

void save_desktop_settings(const std::filesystem::path& dir, const DesktopSettings& s) {
    if (dir.empty()) throw std::runtime_error("no folder for the settings: neither XDG_CONFIG_HOME nor HOME is set");
    std::filesystem::create_directories(dir);
    Json input = input_settings_json(s);
    input["description"] = "cave's desktop controls, over content/input/default.json (written by the settings page)";
    write_whole(dir / input_file, input.dump(2) + "\n");
    Json desktop = Json::object();
    desktop["description"] = "cave's desktop display and sound (written by the settings page)";
    if (s.fov_deg) desktop["fov_deg"] = *s.fov_deg;
    desktop["volume"] = s.volume;
    desktop["fullscreen"] = s.fullscreen;
    write_whole(dir / desktop_file, desktop.dump(2) + "\n");
}

Json input_settings_json(const DesktopSettings& s) {
    Json input = Json::object();
    Json keys = Json::object();
    for (const auto& [action, names] : s.keys) keys[action] = names.size() == 1 ? Json(names.front()) : Json(names);
    input["keys"] = keys;
    input["mouse_sensitivity"] = s.mouse_sensitivity;
    input["invert_y"] = s.invert_y;
    return input;
}

DesktopSettings parse_input_settings(const JsonDocument& doc, const ActionMapConfig& base) {
    DesktopSettings s;
    read_input_settings(doc, base, s);
    return s;
}

std::vector<std::string> keyboard_keys(const ActionMapConfig& map, const std::string& action) {
    ActionMapConfig& m = const_cast<ActionMapConfig&>(map);  // the finders do not write
    const auto key = [](const std::string& channel) { return channel.substr(std::string("keyboard.").size()); };
    if (const AxisConfig* a = find_axis(m, action)) {
        for (const AxisBinding& b : a->bindings)
            if (is_keyboard(b.positive) && is_keyboard(b.negative)) return {key(b.positive), key(b.negative)};
        return {};
    }
    std::vector<std::string> keys;
    if (const ButtonConfig* b = find_button(m, action))
        for (const std::string& c : b->bindings)
            if (is_keyboard(c)) keys.push_back(key(c));
    return keys;
}

ActionMapConfig apply_input_settings(ActionMapConfig map, const DesktopSettings& s) {
    for (const auto& [action, names] : s.keys) {
        if (AxisConfig* a = find_axis(map, action)) {
            auto& bindings = a->bindings;
            std::erase_if(bindings, [](const AxisBinding& b) { return is_keyboard(b.positive) || is_keyboard(b.negative); });
            AxisBinding b;
            b.positive = "keyboard." + names.front();
            if (names.size() > 1) b.negative = "keyboard." + names[1];
            bindings.insert(bindings.begin(), b);
        } else if (ButtonConfig* button = find_button(map, action)) {
            auto& bindings = button->bindings;
            const auto first = std::find_if(bindings.begin(), bindings.end(), is_keyboard);
            const auto at = static_cast<std::size_t>(first - bindings.begin());
            std::erase_if(bindings, is_keyboard);
            std::vector<std::string> channels;
            for (const std::string& k : names) channels.push_back("keyboard." + k);
            bindings.insert(bindings.begin() + static_cast<std::ptrdiff_t>(std::min(at, bindings.size())), channels.begin(), channels.end());
        }
    }
    for (AxisConfig& a : map.axes) {
        const bool look = a.name == map.head.look_x || a.name == map.head.look_y;
        if (!look) continue;
        for (AxisBinding& b : a.bindings)
            if (b.axis.rfind("mouse.", 0) == 0) b.scale *= s.mouse_sensitivity;
        if (a.name == map.head.look_y && s.invert_y) a.invert = !a.invert;
    }
    return map;
}

}  // namespace cave
