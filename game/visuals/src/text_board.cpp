#include "cave/visuals/text_board.hpp"

#include <imgui.h>
#include <imgui_internal.h>

#include "cave/ui/ui_context.hpp"

namespace cave {

namespace {

// Writes quad `q` of `prim` (4 vertices, 2 triangles already indexed) as the rectangle
// [min, max] in x-y at z, with the uv rectangle [uv0, uv1].
void set_quad(MeshPrimitive& prim, std::size_t q, vec2 min, vec2 max, float z, vec2 uv0, vec2 uv1) {
    const std::size_t v = q * 4;
    prim.positions[v + 0] = vec3(min.x, max.y, z);
    prim.positions[v + 1] = vec3(max.x, max.y, z);
    prim.positions[v + 2] = vec3(max.x, min.y, z);
    prim.positions[v + 3] = vec3(min.x, min.y, z);
    prim.uvs[v + 0] = vec2(uv0.x, uv0.y);
    prim.uvs[v + 1] = vec2(uv1.x, uv0.y);
    prim.uvs[v + 2] = vec2(uv1.x, uv1.y);
    prim.uvs[v + 3] = vec2(uv0.x, uv1.y);
}

MeshPrimitive quads(std::size_t count, MaterialHandle material) {
    MeshPrimitive p;
    p.positions.assign(count * 4, vec3(0.0f));
    p.normals.assign(count * 4, vec3(0, 0, 1));
    p.uvs.assign(count * 4, vec2(0.0f));
    for (std::uint32_t q = 0; q < count; ++q)
        for (std::uint32_t i : {0u, 2u, 1u, 0u, 3u, 2u}) p.indices.push_back(q * 4 + i);  // counter-clockwise seen from +z
    p.material = material;
    return p;
}

}  // namespace

TextBoard::TextBoard(AssetStore& assets, const UiContext& ui, TextBoardStyle style, std::size_t max_glyphs)
    : font_(ui.body()), style_(style), max_glyphs_(max_glyphs) {
    Material panel;
    panel.name = "text board panel";
    panel.base_color_factor = vec4(0.0f, 0.0f, 0.0f, style.panel_alpha);
    panel.metallic = 0.0f;
    panel.alpha_mode = AlphaMode::blend;
    panel.double_sided = true;
    panel.on_top = true;
    Mesh mesh;
    mesh.name = "text board";
    mesh.dynamic = true;
    mesh.primitives.push_back(quads(1, assets.add(panel)));
    for (int c = 0; c < 2; ++c) {
        Material glyphs;
        glyphs.name = "text board glyphs";
        glyphs.base_color_factor = vec4(0.0f, 0.0f, 0.0f, 1.0f);  // all the colour is emitted
        glyphs.base_color_texture = ui.atlas();
        glyphs.emissive = style.colors[c];
        glyphs.metallic = 0.0f;
        glyphs.alpha_mode = AlphaMode::blend;
        glyphs.double_sided = true;
        glyphs.on_top = true;
        mesh.primitives.push_back(quads(max_glyphs, assets.add(glyphs)));
    }
    for (MeshPrimitive& p : mesh.primitives) p.bounds = Aabb{vec3(-0.1f, -2.0f, -0.1f), vec3(style.width_m + 0.1f, 0.1f, 0.1f)};
    mesh.bounds = mesh.primitives.front().bounds;
    mesh_ = assets.add(std::move(mesh));
}

std::size_t TextBoard::set_text(AssetStore& assets, const std::vector<TextBoardLine>& lines) {
    const ImFont& font = *static_cast<const ImFont*>(font_);
    const float metres_per_px = style_.line_height_m / font.FontSize;
    const float wrap_px = (style_.width_m - 2 * style_.padding_m) / metres_per_px;
    Mesh& mesh = assets.edit(mesh_);
    std::size_t used[2] = {0, 0};
    float y = -style_.padding_m;  // the current line's top
    std::size_t drawn = 0;
    for (const TextBoardLine& line : lines) {
        MeshPrimitive& prim = mesh.primitives[1 + static_cast<std::size_t>(line.style != 0)];
        std::size_t& q = used[line.style != 0];
        const char* text = line.text.c_str();
        const char* end = text + line.text.size();
        while (text < end) {
            const char* wrap = font.CalcWordWrapPositionA(1.0f, text, end, wrap_px);
            if (wrap == text) ++wrap;  // a word longer than the line: cut it
            float x = style_.padding_m;
            for (const char* c = text; c < wrap;) {
                unsigned int code = 0;
                c += ImTextCharFromUtf8(&code, c, wrap);
                if (code == '\n') break;
                const ImFontGlyph* g = font.FindGlyph(static_cast<ImWchar>(code));
                if (!g) continue;
                if (g->Visible && q < max_glyphs_)
                    set_quad(prim, q++, vec2(x + g->X0 * metres_per_px, y - g->Y1 * metres_per_px),
                             vec2(x + g->X1 * metres_per_px, y - g->Y0 * metres_per_px), 0.002f, vec2(g->U0, g->V0), vec2(g->U1, g->V1));
                x += g->AdvanceX * metres_per_px;
            }
            y -= style_.line_height_m;
            ++drawn;
            text = wrap;
            while (text < end && (*text == ' ' || *text == '\n')) ++text;
        }
    }
    for (int c = 0; c < 2; ++c) {  // the unused quads: nothing
        MeshPrimitive& prim = mesh.primitives[1 + static_cast<std::size_t>(c)];
        for (std::size_t q = used[c]; q < max_glyphs_; ++q) set_quad(prim, q, vec2(0.0f), vec2(0.0f), 0.0f, vec2(0.0f), vec2(0.0f));
    }
    const float bottom = y - style_.padding_m + style_.line_height_m * 0.25f;
    set_quad(mesh.primitives[0], 0, vec2(0.0f, drawn ? bottom : 0.0f), vec2(drawn ? style_.width_m : 0.0f, 0.0f), 0.0f, vec2(0.0f), vec2(0.0f));
    return drawn;
}

}  // namespace cave
