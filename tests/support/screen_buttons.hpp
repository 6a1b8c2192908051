#pragma once
// Finding Dear ImGui's buttons on a captured screen by their colour (its default blue over a
// dark panel), so a test clicks where a player would.
#include <cstdint>
#include <vector>

#include "cave/render/image.hpp"

namespace cave::test {

inline bool imgui_button_blue(const std::uint8_t* p) { return p[2] > 150 && p[0] < 110 && p[2] > p[0] + 60; }

// The tops of the menu's buttons down column `x` (ImGui's blue over the dark panel; a
// column left of the labels), top to bottom.
inline std::vector<std::uint32_t> button_rows(const ImageRgba8& image, std::uint32_t x) {
    std::vector<std::uint32_t> tops;
    bool inside = false;
    for (std::uint32_t y = 0; y < image.height; ++y) {
        const bool blue = imgui_button_blue(image.at(x, y));
        if (blue && !inside) tops.push_back(y);
        inside = blue;
    }
    return tops;
}

// The left edges of the blue button spans along row `y`, left to right.
inline std::vector<std::uint32_t> button_columns(const ImageRgba8& image, std::uint32_t y) {
    std::vector<std::uint32_t> lefts;
    bool inside = false;
    for (std::uint32_t x = 0; x < image.width; ++x) {
        const bool blue = imgui_button_blue(image.at(x, y));
        if (blue && !inside) lefts.push_back(x);
        inside = blue;
    }
    return lefts;
}

// The first row, from the bottom up, with exactly `count` buttons along it; 0 when none.
inline std::uint32_t row_of_buttons(const ImageRgba8& image, std::size_t count) {
    for (std::uint32_t y = image.height - 1; y > 0; --y)
        if (button_columns(image, y).size() == count) return y;
    return 0;
}

}  // namespace cave::test
