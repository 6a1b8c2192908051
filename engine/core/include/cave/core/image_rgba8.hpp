#pragma once
// An 8-bit RGBA image in memory, rows top to bottom (sRGB-encoded colour). PNG files and
// comparisons are engine/render's (cave/render/image.hpp); the projectors' correction
// (engine/warp) works on it without a renderer.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

namespace cave {

struct ImageRgba8 {
    std::uint32_t width = 0;
    std::uint32_t height = 0;
    std::vector<std::uint8_t> pixels;  // rows top to bottom

    const std::uint8_t* at(std::uint32_t x, std::uint32_t y) const { return &pixels[(std::size_t{y} * width + x) * 4]; }
};

// An 8-bit sRGB value as linear light (0..1), and back (rounded, clamped).
inline float srgb_to_linear(std::uint8_t v) {
    const float c = static_cast<float>(v) / 255.0f;
    return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f);
}
inline std::uint8_t linear_to_srgb(float l) {
    l = std::clamp(l, 0.0f, 1.0f);
    const float c = l <= 0.0031308f ? l * 12.92f : 1.055f * std::pow(l, 1.0f / 2.4f) - 0.055f;
    return static_cast<std::uint8_t>(std::lround(c * 255.0f));
}

}  // namespace cave
