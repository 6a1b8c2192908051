#include "cave/input/binding_names.hpp"

#include <algorithm>

namespace cave {

namespace {

bool starts_with(std::string_view s, std::string_view prefix) { return s.substr(0, prefix.size()) == prefix; }

// The part after the device: "button.1" of "wiimote.0.button.1".
std::string_view channel_rest(std::string_view channel) {
    const std::string device = channel_device(channel);
    return channel.size() > device.size() + 1 ? channel.substr(device.size() + 1) : std::string_view();
}

std::string gamepad_name(std::string_view element) {
    static const std::pair<std::string_view, std::string_view> names[] = {
        {"a", "A"},
        {"b", "B"},
        {"x", "X"},
        {"y", "Y"},
        {"left_bumper", "LB"},
        {"right_bumper", "RB"},
        {"left_trigger", "LT"},
        {"right_trigger", "RT"},
        {"back", "Back"},
        {"start", "Start"},
        {"guide", "Guide"},
        {"left_thumb", "the left stick's button"},
        {"right_thumb", "the right stick's button"},
        {"dpad_up", "D-pad up"},
        {"dpad_down", "D-pad down"},
        {"dpad_left", "D-pad left"},
        {"dpad_right", "D-pad right"},
        {"left_x", "the left stick"},
        {"left_y", "the left stick"},
        {"right_x", "the right stick"},
        {"right_y", "the right stick"},
    };
    for (const auto& [key, name] : names)
        if (key == element) return std::string(name);
    return std::string(element);
}

std::string wiimote_name(std::string_view rest) {
    if (starts_with(rest, "button.")) {
        const std::string_view b = rest.substr(7);
        if (b == "1" || b == "2") return "button " + std::string(b);
        if (b == "plus") return "+";
        if (b == "minus") return "-";
        if (b == "home") return "Home";
        return std::string(b);
    }
    if (starts_with(rest, "nunchuk.")) return std::string(rest.substr(8));  // C, Z
    if (starts_with(rest, "stick")) return "the Nunchuk stick";
    if (starts_with(rest, "accel")) return "tilting the remote";
    return std::string(rest);
}

// The button or digital axis binding's channels of action `name`, in the map's order;
// false when the map has no such action.
bool action_channels(const ActionMapConfig& map, std::string_view name, std::vector<std::vector<std::string>>& out) {
    for (const ButtonConfig& b : map.buttons)
        if (b.name == name) {
            for (const std::string& c : b.bindings) out.push_back({c});
            return true;
        }
    for (const AxisConfig& a : map.axes)
        if (a.name == name) {
            for (const AxisBinding& b : a.bindings) {
                if (!b.axis.empty()) out.push_back({b.axis});
                else if (!b.positive.empty() && !b.negative.empty()) out.push_back({b.positive, b.negative});
                else if (!b.positive.empty()) out.push_back({b.positive});
            }
            return true;
        }
    return false;
}

std::string binding_text(const std::vector<std::string>& channels) {
    std::string text;
    for (const std::string& c : channels) text += (text.empty() ? "" : " / ") + channel_display_name(c);
    return text;
}

}  // namespace

std::string channel_device(std::string_view channel) {
    const std::size_t first = channel.find('.');
    if (first == std::string_view::npos) return std::string(channel);
    const std::string_view head = channel.substr(0, first);
    // Devices with an instance ("gamepad.0", "wiimote.1") or a name ("gpio.extinguisher").
    if (head == "gamepad" || head == "wiimote" || head == "gpio" || head == "kinect" || head == "head" || head == "dtrack" || head == "natnet" ||
        head == "vrpn") {
        const std::size_t second = channel.find('.', first + 1);
        return std::string(channel.substr(0, second));
    }
    return std::string(head);
}

std::string channel_display_name(std::string_view channel) {
    const std::string device = channel_device(channel);
    const std::string_view rest = channel_rest(channel);
    if (device == "keyboard") return std::string(rest);
    if (device == "mouse") {
        if (rest == "left" || rest == "right" || rest == "middle") return "the " + std::string(rest) + " mouse button";
        return "the mouse";
    }
    if (starts_with(device, "gamepad.")) {
        const std::size_t dot = rest.find('.');
        return gamepad_name(dot == std::string_view::npos ? rest : rest.substr(dot + 1));
    }
    if (starts_with(device, "wiimote.")) return wiimote_name(rest);
    if (starts_with(device, "gpio.")) return "the extinguisher's " + std::string(rest);
    if (starts_with(device, "console.")) return "the console";
    const std::size_t dot = channel.rfind('.');
    return std::string(dot == std::string_view::npos ? channel : channel.substr(dot + 1));
}

std::string action_binding_name(const ActionMapConfig& map, std::string_view name, std::string_view device, const ActionMap* bound) {
    std::vector<std::vector<std::string>> bindings;
    if (!action_channels(map, name, bindings) || bindings.empty()) return {};
    for (const auto& b : bindings)
        if (channel_device(b.front()) == device) return binding_text(b);
    // The keyboard and the mouse are one player's two hands at a desk.
    const std::string_view companion = device == "mouse" ? "keyboard" : device == "keyboard" ? "mouse" : "";
    for (const auto& b : bindings)
        if (!companion.empty() && channel_device(b.front()) == companion) return binding_text(b);
    if (bound)
        for (const auto& b : bindings)
            if (bound->is_bound(b.front())) return binding_text(b);
    return binding_text(bindings.front());
}

std::string fill_action_names(std::string_view text, const ActionMapConfig& map, std::string_view device, const ActionMap* bound) {
    std::string out;
    out.reserve(text.size());
    std::size_t at = 0;
    while (at < text.size()) {
        const std::size_t open = text.find('{', at);
        const std::size_t close = open == std::string_view::npos ? open : text.find('}', open);
        if (close == std::string_view::npos) break;
        out.append(text.substr(at, open - at));
        const std::string_view action = text.substr(open + 1, close - open - 1);
        const std::string name = action_binding_name(map, action, device, bound);
        if (name.empty()) out.append(text.substr(open, close - open + 1));
        else out += name;
        at = close + 1;
    }
    out.append(text.substr(std::min(at, text.size())));
    return out;
}

std::vector<std::string> unknown_action_names(std::string_view text, const ActionMapConfig& map) {
    std::vector<std::string> unknown;
    std::size_t at = 0;
    while (true) {
        const std::size_t open = text.find('{', at);
        const std::size_t close = open == std::string_view::npos ? open : text.find('}', open);
        if (close == std::string_view::npos) break;
        const std::string action(text.substr(open + 1, close - open - 1));
        std::vector<std::vector<std::string>> ignored;
        if (!action_channels(map, action, ignored) && std::find(unknown.begin(), unknown.end(), action) == unknown.end()) unknown.push_back(action);
        at = close + 1;
    }
    return unknown;
}

}  // namespace cave
