#include "cave/run/run_desktop.hpp"

#include <iostream>

#include "cave/play/desktop_settings.hpp"
#include "cave/play/training_game.hpp"

namespace cave {

namespace {

bool live_desktop(const RunOptions& o, const RunPlan& plan) {
    return o.window && plan.training && !plan.replay && !plan.training->bot && !o.resume_from && !o.input && !plan.render_node;
}

}  // namespace

void plan_desktop_input(const RunOptions& o, RunPlan& plan, ActionMapConfig& actions) {
    if (plan.replay) {
        const auto recorded = plan.recorded.extra.find("input_settings");
        if (recorded == plan.recorded.extra.end() || o.input) return;
        const JsonDocument doc = parse_json(recorded->second, plan.replay->path().string() + " (metadata input_settings)");
        actions = apply_input_settings(std::move(actions), parse_input_settings(doc, actions));  // ConfigError: exit 1
        plan.input_settings = recorded->second;
        return;
    }
    if (!live_desktop(o, plan)) return;
    std::vector<std::string> problems;
    plan.desktop = std::make_shared<DesktopSettings>(load_desktop_settings(user_config_dir(), actions, problems));
    for (const std::string& p : problems) std::cerr << "cave run: warning: " << p << std::endl;
    plan.desktop_base_actions = actions;
    actions = apply_input_settings(std::move(actions), *plan.desktop);
    plan.input_settings = input_settings_json(*plan.desktop).dump();
}

DisplayConfig with_horizontal_fov(DisplayConfig display, vec3 head, float fov_deg) {
    if (display.screens.size() != 1) return display;
    Screen& s = display.screens.front();
    const vec3 centre = s.centre();
    const vec3 right = s.lower_right - s.lower_left, up = s.upper_left - s.lower_left;
    const vec3 normal = glm::normalize(glm::cross(right, up));
    const float distance = std::abs(glm::dot(centre - head, normal));
    const float half_width = 0.5f * glm::length(right);
    if (distance <= 0 || half_width <= 0) return display;
    const float factor = distance * std::tan(glm::radians(std::clamp(fov_deg, 20.0f, 120.0f)) * 0.5f) / half_width;
    s.lower_left = centre + (s.lower_left - centre) * factor;
    s.lower_right = centre + (s.lower_right - centre) * factor;
    s.upper_left = centre + (s.upper_left - centre) * factor;
    return display;
}

void plan_desktop_display(const RunOptions& o, RunPlan& plan) {
    if (!plan.desktop) return;
    const DesktopSettings& d = *plan.desktop;
    if (RenderSettings* r = plan.session.render ? &*plan.session.render : nullptr) {
        if (d.fov_deg && r->display && r->display->screens.size() == 1) r->display = with_horizontal_fov(*r->display, r->head.position, *d.fov_deg);
        r->fullscreen = o.fullscreen || (d.fullscreen && !o.size);  // an asked-for size wins over the setting
    }
    plan.training->game->set_desktop_settings(plan.desktop, user_config_dir(), plan.desktop_base_actions);
}

}  // namespace cave
