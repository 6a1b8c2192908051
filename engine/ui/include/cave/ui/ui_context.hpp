#pragma once
// Dear ImGui for the engine: a context with the engine's fonts, whose frames end in a
// draw list's screen layer (cave/render/draw_list.hpp), drawn by the renderer over the
// scene in a window and in headless images alike.
//
//   UiContext ui(assets);
//   ui.begin_frame({1280, 720}, dt);
//   ImGui::Begin("hud"); ImGui::TextUnformatted("Open the door (E)"); ImGui::End();
//   ui.end_frame(draws.screen);
//
// Input comes as a UiInput the caller fills each frame (a window's cursor, buttons and held
// keys, polled): ImGui's GLFW backend would install GLFW callbacks over the engine's own
// keyboard and mouse devices'. Text is DejaVu Sans (Debian's fonts-dejavu-core) at sizes made for a 720-pixel-high
// image and scaled with the image's height; without the font file, ImGui's own font,
// scaled up, and a warning. ImGui's context is process-global: one UiContext per thread
// that draws, made and used on that thread.
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include <imgui.h>

#include "cave/core/math.hpp"
#include "cave/render/draw_list.hpp"
#include "cave/scene/assets.hpp"

namespace cave {

// What the player does to the interface this frame.
struct UiInput {
    vec2 mouse{-1.0f};  // pixels from the image's top left; negative: not over it
    bool mouse_down[3] = {false, false, false};  // left, right, middle
    float wheel = 0;  // notches, up positive
    // The keys held now, by the keyboard stream's names ("Escape", "Enter", "Up", "E").
    std::vector<std::string> keys_down;
    bool held(std::string_view key) const;
};

struct UiOptions {
    std::filesystem::path font_file = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";
    std::filesystem::path bold_font_file = "/usr/share/fonts/truetype/dejavu/DejaVuSans-Bold.ttf";
    float body_px = 34;  // ImGui's size is ascent to descent: a capital 21 px high at the reference height
    float title_px = 48;
    float small_px = 26;  // menus' secondary text only: the HUD keeps to the body size
    float reference_height = 720;  // the image height the sizes are for
};

class UiContext {
public:
    // Builds the font atlas and adds it to `assets` as a texture.
    explicit UiContext(AssetStore& assets, const UiOptions& options = {});
    ~UiContext();
    UiContext(const UiContext&) = delete;
    UiContext& operator=(const UiContext&) = delete;

    // A frame for an image of `size` pixels: ImGui:: calls build it until end_frame, which
    // appends its triangles to `out`. `dt`: seconds since the last frame (0: none).
    void begin_frame(glm::uvec2 size, float dt, const UiInput* input = nullptr);
    void end_frame(ScreenLayer& out);

    // The fonts (push one with ImGui::PushFont).
    ImFont* body() const { return body_; }
    ImFont* title() const { return title_; }
    ImFont* small() const { return small_; }
    // The image's height over the reference height: sizes in pixels scale with it.
    float scale() const { return scale_; }
    TextureHandle atlas() const { return atlas_; }
    // Why the built-in font is used (the font file was missing); empty otherwise.
    const std::string& font_warning() const { return font_warning_; }

private:
    ImGuiContext* context_ = nullptr;
    ImFont* body_ = nullptr;
    ImFont* title_ = nullptr;
    ImFont* small_ = nullptr;
    TextureHandle atlas_;
    float scale_ = 1;
    float reference_height_ = 720;
    bool in_frame_ = false;
    std::string font_warning_;
};

// ImGui's draw data as screen-layer triangles, appended to `out` (exposed for tests).
void append_draw_data(const ImDrawData& data, ScreenLayer& out);

}  // namespace cave
