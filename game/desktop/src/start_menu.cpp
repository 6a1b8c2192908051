#include "cave/desktop/start_menu.hpp"

#include <algorithm>

#include "cave/core/log.hpp"
#include "cave/play/settings_page.hpp"
#include "cave/training/scenario.hpp"

namespace cave {

std::vector<ScenarioEntry> list_scenarios(const std::filesystem::path& content) {
    std::vector<ScenarioEntry> out;
    std::error_code ec;
    for (const auto& entry : std::filesystem::directory_iterator(content / "scenarios", ec)) {
        if (entry.path().extension() != ".json") continue;
        try {
            const training::Scenario s = training::load_scenario(entry.path());
            out.push_back({entry.path().stem().string(), s.title.empty() ? entry.path().stem().string() : s.title,
                           s.summary.empty() ? s.description : s.summary});
        } catch (const std::exception& e) {
            log_warn("menu", "{}: left out of the menu: {}", entry.path().string(), e.what());
        }
    }
    std::sort(out.begin(), out.end(), [](const ScenarioEntry& a, const ScenarioEntry& b) { return a.name < b.name; });
    return out;
}

std::optional<StartChoice> run_start_menu(MenuWindow& window, const StartMenuSetup& setup) {
    if (setup.scenarios.empty()) throw std::runtime_error("the start menu has no scenario to offer (content/scenarios/*.json)");
    std::size_t selected = 0;
    for (std::size_t i = 0; i < setup.scenarios.size(); ++i)
        if (setup.scenarios[i].name == (setup.selected.empty() ? "residential" : setup.selected)) selected = i;
    std::size_t input = 0;
    std::unique_ptr<SettingsPage> settings;
    if (setup.settings) settings = std::make_unique<SettingsPage>(setup.settings, setup.settings_dir, setup.base_actions);
    bool settings_open = false;
    std::optional<StartChoice> choice;
    bool quit = false;
    log_info("menu", "the start menu is open");
    const auto build = [&](const UiContext& ui, const UiInput& in) {
        const float s = ui.scale();
        const ImVec2 size = ImGui::GetIO().DisplaySize;
        ImGui::SetNextWindowPos(ImVec2(0, 0));
        ImGui::SetNextWindowSize(size);
        ImGui::Begin("menu", nullptr, ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_NoSavedSettings | ImGuiWindowFlags_NoMove);
        ImGui::PushFont(ui.title());
        ImGui::TextUnformatted(settings_open ? "Settings" : "Fire extinguisher training");
        ImGui::PopFont();
        ImGui::Separator();
        if (settings_open) {
            ImGui::PushFont(ui.small());
            settings_open = settings->draw(&in, s);
            ImGui::PopFont();
            ImGui::End();
            return;
        }
        // Scenarios on the left, the chosen one's description on the right.
        ImGui::BeginChild("scenarios", ImVec2(600 * s, size.y - 230 * s), true);
        ImGui::PushFont(ui.small());
        for (std::size_t i = 0; i < setup.scenarios.size(); ++i)
            if (ImGui::Selectable(setup.scenarios[i].title.c_str(), i == selected, 0, ImVec2(0, 44 * s))) selected = i;
        ImGui::PopFont();
        ImGui::EndChild();
        ImGui::SameLine();
        ImGui::BeginChild("description", ImVec2(0, size.y - 230 * s), true);
        ImGui::TextWrapped("%s", setup.scenarios[selected].description.c_str());
        ImGui::EndChild();
        ImGui::TextUnformatted("Play with:");
        for (std::size_t i = 0; i < setup.inputs.size(); ++i) {
            ImGui::SameLine();
            if (ImGui::RadioButton(setup.inputs[i].label.c_str(), input == i)) input = i;
        }
        const ImVec2 button(220 * s, 0);
        if (ImGui::Button("Start", button)) choice = StartChoice{setup.scenarios[selected].name, setup.inputs.at(input).device};
        ImGui::SameLine();
        if (settings && ImGui::Button("Settings", button)) settings_open = true;
        ImGui::SameLine();
        if (ImGui::Button("Quit", button)) quit = true;
        ImGui::End();
    };
    while (!choice && !quit)
        if (!window.frame(build)) break;
    if (choice) log_info("menu", "start {} with {}", choice->scenario, choice->input);
    return choice;
}

}  // namespace cave
