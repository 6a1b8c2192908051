#include "cave/desktop/end_screen.hpp"

#include <spawn.h>

#include <cstdio>

#include "cave/core/log.hpp"

extern char** environ;

namespace cave {

namespace {

// The report in the desktop's browser; false when xdg-open cannot be started.
bool open_in_browser(const std::filesystem::path& html) {
    const std::string file = html.string();
    char* argv[] = {const_cast<char*>("xdg-open"), const_cast<char*>(file.c_str()), nullptr};
    pid_t pid = 0;
    if (posix_spawnp(&pid, "xdg-open", nullptr, nullptr, argv, environ) != 0) return false;
    return true;  // it runs on; its exit is reaped when the program ends
}

std::string seconds_text(const Json& value) {
    if (!value.is_number()) return "-";
    char text[32];
    std::snprintf(text, sizeof text, "%.1f s", value.get<double>());
    return text;
}

}  // namespace

EndChoice run_end_screen(MenuWindow& window, const Json& report, const std::filesystem::path& html) {
    const std::string outcome = report.value("outcome", std::string("-"));
    const std::string reason = report.value("reason", std::string());
    const int score = report.value("score", 0);
    const bool passed = report.value("passed", false);
    const Json pass = report.contains("pass") ? report["pass"] : Json::object();
    std::optional<EndChoice> choice;
    std::string note;
    log_info("menu", "the end screen is open: {}, score {}", outcome, score);
    const auto build = [&](const UiContext& ui, const UiInput&) {
        const float s = ui.scale();
        const ImVec2 size = ImGui::GetIO().DisplaySize;
        ImGui::SetNextWindowPos(ImVec2(size.x * 0.5f, size.y * 0.5f), ImGuiCond_Always, ImVec2(0.5f, 0.5f));
        ImGui::Begin("end", nullptr, ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_NoSavedSettings | ImGuiWindowFlags_AlwaysAutoResize);
        ImGui::PushFont(ui.title());
        ImGui::TextUnformatted(report.value("title", std::string("Training")).c_str());
        ImGui::PopFont();
        const std::string line = outcome + (reason.empty() ? "" : " (" + reason + ")");
        ImGui::Text("Outcome: %s", line.c_str());
        ImGui::TextColored(passed ? ImVec4(0.45f, 0.9f, 0.45f, 1) : ImVec4(1.0f, 0.55f, 0.4f, 1), "Score %d / 100: %s", score,
                           passed ? "passed" : "not passed");
        ImGui::Separator();
        if (ImGui::BeginTable("pass", 2, ImGuiTableFlags_BordersInnerH)) {
            const std::pair<const char*, const char*> steps[] = {
                {"pull", "Pull the pin"}, {"aim", "Aim at the base"}, {"squeeze", "Squeeze"}, {"sweep", "Sweep"}};
            for (const auto& [key, label] : steps) {
                ImGui::TableNextRow();
                ImGui::TableNextColumn();
                ImGui::TextUnformatted(label);
                ImGui::TableNextColumn();
                ImGui::TextUnformatted(seconds_text(pass.value(key, Json())).c_str());
            }
            ImGui::EndTable();
        }
        ImGui::Separator();
        const ImVec2 button(260 * s, 0);
        if (ImGui::Button("Open the report", button)) note = open_in_browser(html) ? "opened in the browser" : "the report: " + html.string();
        ImGui::SameLine();
        if (ImGui::Button("Try again", button)) choice = EndChoice::try_again;
        ImGui::SameLine();
        if (ImGui::Button("Menu", button)) choice = EndChoice::menu;
        ImGui::SameLine();
        if (ImGui::Button("Quit", button)) choice = EndChoice::quit;
        if (!note.empty()) ImGui::TextDisabled("%s", note.c_str());
        ImGui::End();
    };
    while (!choice)
        if (!window.frame(build)) return EndChoice::quit;
    return *choice;
}

}  // namespace cave
