#include "cave/play/settings_page.hpp"

#include <algorithm>
#include <cmath>

#include "cave/core/log.hpp"
#include "cave/ui/ui_context.hpp"

namespace cave {

SettingsPage::SettingsPage(std::shared_ptr<DesktopSettings> settings, std::filesystem::path dir, ActionMapConfig base)
    : settings_(std::move(settings)), dir_(std::move(dir)), base_(std::move(base)) {}

std::string SettingsPage::waiting_for() const { return capturing_ ? rebindable_keys()[*capturing_].label : ""; }

void SettingsPage::save() {
    try {
        save_desktop_settings(dir_, *settings_);
        save_error_.clear();
        log_info("settings", "saved to {}", dir_.string());
    } catch (const std::exception& e) {
        save_error_ = std::string("not saved: ") + e.what();
        log_warn("settings", "{}", save_error_);
    }
}

// The first key pressed since the row was clicked becomes its key; Esc cancels.
void SettingsPage::capture_key(const UiInput* input) {
    if (!capturing_ || !input) return;
    for (const std::string& key : input->keys_down) {
        if (std::find(held_when_asked_.begin(), held_when_asked_.end(), key) != held_when_asked_.end()) continue;
        const RebindableKey& row = rebindable_keys()[*capturing_];
        capturing_.reset();
        if (key == "Escape") return;
        std::vector<std::string> keys = keyboard_keys(apply_input_settings(base_, *settings_), row.action);
        if (keys.size() <= static_cast<std::size_t>(row.index)) keys.resize(static_cast<std::size_t>(row.index) + 1, key);
        keys[static_cast<std::size_t>(row.index)] = key;
        settings_->keys[row.action] = keys;
        log_info("settings", "{}: {}", row.label, key);
        save();
        return;
    }
    held_when_asked_ = input->keys_down;  // keys let go of count again
}

bool SettingsPage::draw(const UiInput* input, float scale) {
    capture_key(input);
    DesktopSettings& s = *settings_;
    bool changed = false;
    // Two columns: the mouse, the view and the sound on the left, the keys on the right.
    if (ImGui::BeginTable("settings", 2, ImGuiTableFlags_SizingFixedFit)) {
        ImGui::TableNextColumn();
        ImGui::PushItemWidth(240 * scale);
        changed |= ImGui::SliderFloat("Mouse sensitivity", &s.mouse_sensitivity, 0.2f, 3.0f, "%.2f");
        changed |= ImGui::Checkbox("Invert the mouse's up and down", &s.invert_y);
        float fov = s.fov_deg.value_or(48.0f);
        if (ImGui::SliderFloat("Field of view", &fov, 30.0f, 100.0f, "%.0f deg")) {
            s.fov_deg = std::round(fov);
            changed = true;
        }
        float percent = s.volume * 100.0f;
        if (ImGui::SliderFloat("Volume", &percent, 0.0f, 100.0f, "%.0f %%")) {
            s.volume = percent / 100.0f;
            changed = true;
        }
        changed |= ImGui::Checkbox("Full screen", &s.fullscreen);
        ImGui::PopItemWidth();
        ImGui::TableNextColumn();
        const ActionMapConfig effective = apply_input_settings(base_, s);
        for (std::size_t r = 0; r < rebindable_keys().size(); ++r) {
            const RebindableKey& row = rebindable_keys()[r];
            const std::vector<std::string> keys = keyboard_keys(effective, row.action);
            const std::string key = keys.size() > static_cast<std::size_t>(row.index) ? keys[static_cast<std::size_t>(row.index)] : "-";
            ImGui::PushID(static_cast<int>(r));
            ImGui::AlignTextToFramePadding();
            ImGui::TextUnformatted(row.label);
            ImGui::SameLine(260 * scale);
            const std::string label = capturing_ == r ? "press a key" : key;
            if (ImGui::Button(label.c_str(), ImVec2(170 * scale, 0))) {
                capturing_ = r;
                held_when_asked_ = input ? input->keys_down : std::vector<std::string>{};
            }
            ImGui::PopID();
        }
        ImGui::EndTable();
    }
    ImGui::TextDisabled("Keys, mouse, view and full screen apply when the scenario starts.");
    if (!save_error_.empty()) ImGui::TextColored(ImVec4(1.0f, 0.5f, 0.4f, 1.0f), "%s", save_error_.c_str());
    if (changed) save();
    const bool back = ImGui::Button("Back", ImVec2(200 * scale, 0));
    return !back;
}

}  // namespace cave
