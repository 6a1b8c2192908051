#pragma once
// Text in the world with a proper font: a board of lines laid out with Dear ImGui's font
// (DejaVu Sans, the UI's atlas: ui_context.hpp), as textured quads on a dark panel -- what
// a CAVE's wall shows where a screen has its HUD. The glyphs are emissive, so the scene's
// lights do not dim them (its smoke does). One dynamic mesh of fixed capacity: each new
// text rewrites its vertices, the unused quads collapsed to nothing.
#include <string>
#include <vector>

#include "cave/core/math.hpp"
#include "cave/scene/assets.hpp"

namespace cave {

class UiContext;

struct TextBoardLine {
    std::string text;
    int style = 0;  // 0: the first colour, 1: the second
};

struct TextBoardStyle {
    float line_height_m = 0.12f;  // ImGui's font size in metres (a capital about 63 % of it)
    float width_m = 2.2f;  // lines wrap at this width
    float padding_m = 0.05f;
    vec3 colors[2] = {vec3(1.0f, 0.95f, 0.6f), vec3(0.75f, 0.85f, 1.0f)};
    float panel_alpha = 0.6f;
};

class TextBoard {
public:
    // `ui` lends its font atlas (a texture in `assets`); the board keeps no reference to it.
    TextBoard(AssetStore& assets, const UiContext& ui, TextBoardStyle style = {}, std::size_t max_glyphs = 400);
    MeshHandle mesh() const { return mesh_; }
    // Lays the lines out from the board's top-left corner at the origin: +x to the right,
    // -y down, facing +z. Glyphs past the capacity are left out. Returns the lines drawn
    // after wrapping.
    std::size_t set_text(AssetStore& assets, const std::vector<TextBoardLine>& lines);

private:
    const void* font_ = nullptr;  // the ImFont laid out with
    TextBoardStyle style_;
    std::size_t max_glyphs_;
    MeshHandle mesh_;
};

}  // namespace cave
