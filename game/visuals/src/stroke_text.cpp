#include "cave/visuals/stroke_text.hpp"

#include <array>

#include <stb/stb_easy_font.h>

namespace cave {

void stroke_text(std::string_view text, vec3 origin, vec3 right, vec3 down, vec4 color, std::vector<LineSegment>& out) {
    // stb_easy_font writes quads of 4 vertices (x, y, z, rgba8), 16 bytes each.
    struct Vertex {
        float x, y, z;
        unsigned char rgba[4];
    };
    static_assert(sizeof(Vertex) == 16);
    std::string copy(text);
    std::vector<Vertex> quads(copy.size() * 64 + 64);
    unsigned char rgba[4] = {255, 255, 255, 255};
    const int count = stb_easy_font_print(0, 0, copy.data(), rgba, quads.data(), static_cast<int>(quads.size() * sizeof(Vertex)));
    for (int q = 0; q < count; ++q) {
        const Vertex* v = &quads[static_cast<std::size_t>(q) * 4];
        const float x0 = v[0].x, y0 = v[0].y, x1 = v[2].x, y1 = v[2].y;
        // Each quad is a stroke one unit thick: its centre line is the stroke.
        vec2 a, b;
        if (x1 - x0 >= y1 - y0) a = {x0, (y0 + y1) / 2}, b = {x1, (y0 + y1) / 2};
        else a = {(x0 + x1) / 2, y0}, b = {(x0 + x1) / 2, y1};
        out.push_back({origin + right * a.x + down * a.y, origin + right * b.x + down * b.y, color});
    }
}

std::vector<std::string> wrap_text(std::string_view text, std::size_t columns) {
    std::vector<std::string> lines;
    std::string line;
    std::size_t i = 0;
    while (i < text.size()) {
        const std::size_t space = text.find(' ', i);
        const std::string_view word = text.substr(i, space == std::string_view::npos ? std::string_view::npos : space - i);
        if (!line.empty() && line.size() + 1 + word.size() > columns) {
            lines.push_back(line);
            line.clear();
        }
        if (!line.empty()) line += ' ';
        line += word;
        if (space == std::string_view::npos) break;
        i = space + 1;
    }
    if (!line.empty()) lines.push_back(line);
    return lines;
}

}  // namespace cave
