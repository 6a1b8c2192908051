#include "cave/input/action_map.hpp"

namespace cave {

ActionMapConfig parse_action_map(const JsonDocument& doc) {
    const ConfigNode root(doc);
    root.expect_object();
    root.expect_only({"description", "axes", "buttons", "head", "aim"});
    ActionMapConfig c;
    if (auto axes = root.find("axes")) {
        for (const ConfigNode& a : axes->elements()) {
            a.expect_object();
            a.expect_only({"name", "bindings", "dead_zone", "sensitivity", "gravity", "snap", "invert"});
            AxisConfig axis;
            axis.name = a.get<std::string>("name");
            axis.dead_zone = a.get_or<float>("dead_zone", 0.0f);
            if (axis.dead_zone < 0 || axis.dead_zone >= 1) a["dead_zone"].fail("must be in [0, 1)");
            axis.sensitivity = a.get_or<float>("sensitivity", 1.0f);
            if (!(axis.sensitivity > 0)) a["sensitivity"].fail("must be positive");
            axis.gravity = a.get_or<float>("gravity", 0.0f);
            if (axis.gravity < 0) a["gravity"].fail("must not be negative");
            axis.snap = a.get_or<bool>("snap", false);
            axis.invert = a.get_or<bool>("invert", false);
            for (const ConfigNode& b : a["bindings"].elements()) {
                b.expect_object();
                b.expect_only({"positive", "negative", "axis", "scale"});
                AxisBinding binding;
                binding.positive = b.get_or<std::string>("positive", "");
                binding.negative = b.get_or<std::string>("negative", "");
                binding.axis = b.get_or<std::string>("axis", "");
                binding.scale = b.get_or<float>("scale", 1.0f);
                if (binding.axis.empty() == binding.positive.empty())
                    b.fail("give either \"axis\" (an analog channel) or \"positive\" (and optionally \"negative\") buttons");
                if (!binding.negative.empty() && binding.positive.empty()) b.fail("\"negative\" needs a \"positive\"");
                axis.bindings.push_back(std::move(binding));
            }
            for (const AxisConfig& other : c.axes)
                if (other.name == axis.name) a["name"].fail("axis \"" + axis.name + "\" is defined twice");
            c.axes.push_back(std::move(axis));
        }
    }
    if (auto buttons = root.find("buttons")) {
        for (const ConfigNode& b : buttons->elements()) {
            b.expect_object();
            b.expect_only({"name", "bindings"});
            ButtonConfig button;
            button.name = b.get<std::string>("name");
            for (const ConfigNode& channel : b["bindings"].elements()) button.bindings.push_back(channel.as_string());
            for (const ButtonConfig& other : c.buttons)
                if (other.name == button.name) b["name"].fail("button \"" + button.name + "\" is defined twice");
            c.buttons.push_back(std::move(button));
        }
    }
    if (auto head = root.find("head")) {
        head->expect_object();
        head->expect_only({"channel", "more_channels", "agree_m", "fresh_s", "position", "min_confidence", "look_x", "look_y"});
        c.head.look_x = head->get_or<std::string>("look_x", "");
        c.head.look_y = head->get_or<std::string>("look_y", "");
        for (const char* key : {"look_x", "look_y"}) {
            const std::string name = head->get_or<std::string>(key, "");
            bool found = name.empty();
            for (const AxisConfig& a : c.axes) found = found || a.name == name;
            if (!found) (*head)[key].fail("names no axis of this map: \"" + name + "\"");
        }
        c.head.channel = head->get_or<std::string>("channel", "");
        if (auto more = head->find("more_channels")) {
            more->expect_array();
            for (std::size_t i = 0; i < more->size(); ++i) c.head.more_channels.push_back((*more)[i].as_string());
        }
        c.head.agree_m = head->positive_or("agree_m", c.head.agree_m);
        c.head.fresh_s = head->positive_or("fresh_s", static_cast<float>(c.head.fresh_s));
        c.head.position = head->get_or<vec3>("position", c.head.position);
        c.head.min_confidence = head->get_or<float>("min_confidence", c.head.min_confidence);
    }
    if (auto aim = root.find("aim")) {
        aim->expect_object();
        aim->expect_only({"channel", "min_confidence", "hold_seconds", "view_offset"});
        c.aim.channel = aim->get_or<std::string>("channel", "");
        c.aim.min_confidence = aim->get_or<float>("min_confidence", c.aim.min_confidence);
        c.aim.hold_seconds = aim->get_or<float>("hold_seconds", c.aim.hold_seconds);
        if (c.aim.hold_seconds < 0) (*aim)["hold_seconds"].fail("expected seconds >= 0");
        c.aim.view_offset = aim->get_or<vec3>("view_offset", c.aim.view_offset);
    }
    return c;
}

ActionMapConfig load_action_map(const std::filesystem::path& file) { return parse_action_map(load_json_file(file)); }

}  // namespace cave
