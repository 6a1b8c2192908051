#pragma once
// An 8-bit RGBA image in memory, rows top to bottom (sRGB-encoded colour). PNG files and
// comparisons are engine/render's (cave/render/image.hpp); the projectors' correction
// (engine/warp) works on it without a renderer.
#include <cstdint>
#include <vector>

namespace cave {

struct ImageRgba8 {
    std::uint32_t width = 0;
    std::uint32_t height = 0;
    std::vector<std::uint8_t> pixels;  // rows top to bottom

    const std::uint8_t* at(std::uint32_t x, std::uint32_t y) const { return &pixels[(std::size_t{y} * width + x) * 4]; }
};

}  // namespace cave
