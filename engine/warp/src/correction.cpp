#include "cave/warp/correction.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace cave {

namespace {

// Grid coordinates of (s, t) in a columns x rows grid spanning 0..1, and the cell's corners.
struct GridSample {
    std::uint32_t x0, y0, x1, y1;
    float fx, fy;
};
GridSample grid_sample(std::uint32_t columns, std::uint32_t rows, bool texel_centres, float s, float t) {
    const auto place = [&](float v, std::uint32_t n) {
        const float g = texel_centres ? v * static_cast<float>(n) - 0.5f : v * static_cast<float>(n - 1);
        return std::clamp(g, 0.0f, static_cast<float>(n - 1));
    };
    const float gx = place(s, columns), gy = place(t, rows);
    GridSample g;
    g.x0 = std::min(static_cast<std::uint32_t>(gx), columns - 1);
    g.y0 = std::min(static_cast<std::uint32_t>(gy), rows - 1);
    g.x1 = std::min(g.x0 + 1, columns - 1);
    g.y1 = std::min(g.y0 + 1, rows - 1);
    g.fx = gx - static_cast<float>(g.x0);
    g.fy = gy - static_cast<float>(g.y0);
    return g;
}

}  // namespace

vec2 WarpMap::at(float s, float t) const {
    const GridSample g = grid_sample(columns, rows, texel_centres, s, t);
    const auto p = [&](std::uint32_t x, std::uint32_t y) { return points[std::size_t{y} * columns + x]; };
    const vec2 a = p(g.x0, g.y0), b = p(g.x1, g.y0), c = p(g.x0, g.y1), d = p(g.x1, g.y1);
    // A corner with nothing (NaN) leaves nothing: the edge of the projected image stays sharp.
    const vec2 top = g.fx == 0.0f ? a : a * (1.0f - g.fx) + b * g.fx;
    const vec2 bottom = g.fx == 0.0f ? c : c * (1.0f - g.fx) + d * g.fx;
    return g.fy == 0.0f ? top : top * (1.0f - g.fy) + bottom * g.fy;
}

float BlendMask::at(float s, float t) const {
    const GridSample g = grid_sample(columns, rows, texel_centres, s, t);
    const auto w = [&](std::uint32_t x, std::uint32_t y) { return weights[std::size_t{y} * columns + x]; };
    const float top = w(g.x0, g.y0) * (1.0f - g.fx) + w(g.x1, g.y0) * g.fx;
    const float bottom = w(g.x0, g.y1) * (1.0f - g.fx) + w(g.x1, g.y1) * g.fx;
    return top * (1.0f - g.fy) + bottom * g.fy;
}

WarpMap identity_warp(std::uint32_t columns, std::uint32_t rows) {
    WarpMap w;
    w.columns = std::max(columns, 2u);
    w.rows = std::max(rows, 2u);
    for (std::uint32_t y = 0; y < w.rows; ++y)
        for (std::uint32_t x = 0; x < w.columns; ++x)
            w.points.emplace_back(static_cast<float>(x) / static_cast<float>(w.columns - 1), static_cast<float>(y) / static_cast<float>(w.rows - 1));
    return w;
}

ImageRgba8 correct_image(const ScreenCorrection& c, const ImageRgba8& image, std::uint32_t width, std::uint32_t height) {
    ImageRgba8 out;
    out.width = width;
    out.height = height;
    out.pixels.assign(std::size_t{width} * height * 4, 0);
    if (image.width == 0 || image.height == 0) return out;
    const float iw = static_cast<float>(image.width), ih = static_cast<float>(image.height);
    for (std::uint32_t y = 0; y < height; ++y) {
        for (std::uint32_t x = 0; x < width; ++x) {
            const float s = (static_cast<float>(x) + 0.5f) / static_cast<float>(width);
            const float t = (static_cast<float>(y) + 0.5f) / static_cast<float>(height);
            const vec2 uv = c.warp ? c.warp->at(s, t) : vec2(s, t);
            std::uint8_t* o = &out.pixels[(std::size_t{y} * width + x) * 4];
            o[3] = 255;
            if (!std::isfinite(uv.x) || !std::isfinite(uv.y) || uv.x < 0.0f || uv.y < 0.0f || uv.x > 1.0f || uv.y > 1.0f) continue;  // black
            const float weight = c.blend ? std::clamp(c.blend->at(s, t), 0.0f, 1.0f) : 1.0f;
            const float black = c.black_level ? std::clamp(c.black_level->at(s, t), 0.0f, 1.0f) : 0.0f;
            // The image's pixel grid: centres at +0.5.
            const float px = uv.x * iw - 0.5f, py = uv.y * ih - 0.5f;
            const float fx0 = std::floor(px), fy0 = std::floor(py);
            const float fx = px - fx0, fy = py - fy0;
            const auto clampx = [&](float v) { return static_cast<std::uint32_t>(std::clamp(v, 0.0f, iw - 1.0f)); };
            const auto clampy = [&](float v) { return static_cast<std::uint32_t>(std::clamp(v, 0.0f, ih - 1.0f)); };
            const std::uint32_t x0 = clampx(fx0), x1 = clampx(fx0 + 1.0f), y0 = clampy(fy0), y1 = clampy(fy0 + 1.0f);
            if (weight == 1.0f && black == 0.0f && std::abs(fx) < 1e-4f && std::abs(fy) < 1e-4f) {  // on a pixel centre: that pixel, exactly
                const std::uint8_t* p = image.at(x0, y0);
                o[0] = p[0], o[1] = p[1], o[2] = p[2];
                continue;
            }
            for (int ch = 0; ch < 3; ++ch) {
                const float top = srgb_to_linear(image.at(x0, y0)[ch]) * (1.0f - fx) + srgb_to_linear(image.at(x1, y0)[ch]) * fx;
                const float bottom = srgb_to_linear(image.at(x0, y1)[ch]) * (1.0f - fx) + srgb_to_linear(image.at(x1, y1)[ch]) * fx;
                o[ch] = linear_to_srgb((top * (1.0f - fy) + bottom * fy) * weight * (1.0f - black) + black);
            }
        }
    }
    return out;
}

std::vector<vec2> test_pattern_crosshairs(std::uint32_t width, std::uint32_t height) {
    const float w = static_cast<float>(width), h = static_cast<float>(height);
    const auto at = [&](float fx, float fy) { return vec2(std::floor(fx * w) + 0.5f, std::floor(fy * h) + 0.5f); };
    return {at(0.5f, 0.5f), at(0.25f, 0.25f), at(0.75f, 0.25f), at(0.25f, 0.75f), at(0.75f, 0.75f)};
}

ImageRgba8 make_test_pattern(std::uint32_t width, std::uint32_t height, std::uint32_t cell) {
    ImageRgba8 img;
    img.width = width;
    img.height = height;
    img.pixels.assign(std::size_t{width} * height * 4, 0);
    const auto put = [&](std::uint32_t x, std::uint32_t y, std::uint8_t r, std::uint8_t g, std::uint8_t b) {
        if (x >= width || y >= height) return;
        std::uint8_t* p = &img.pixels[(std::size_t{y} * width + x) * 4];
        p[0] = r, p[1] = g, p[2] = b, p[3] = 255;
    };
    for (std::uint32_t y = 0; y < height; ++y)
        for (std::uint32_t x = 0; x < width; ++x) {
            put(x, y, 0, 0, 0);
            // Colour ramps across the middle band: red, green, blue, grey, one over another.
            const std::uint32_t band = height / 16;
            if (band > 0 && y >= height / 2 - 2 * band && y < height / 2 + 2 * band && (y / band) % 4 != 3) {
                const auto v = static_cast<std::uint8_t>(x * 255 / std::max(1u, width - 1));
                const std::uint32_t k = (y - (height / 2 - 2 * band)) / band;
                put(x, y, k == 0 || k == 3 ? v : 0, k == 1 || k == 3 ? v : 0, k == 2 || k == 3 ? v : 0);
            }
            if (cell > 0 && (x % cell == 0 || y % cell == 0)) put(x, y, 160, 160, 160);
        }
    // Crosshairs: green, one pixel wide through their centre pixel, 21 pixels across.
    for (const vec2& c : test_pattern_crosshairs(width, height)) {
        const auto cx = static_cast<std::uint32_t>(c.x), cy = static_cast<std::uint32_t>(c.y);
        for (int d = -10; d <= 10; ++d) {
            put(static_cast<std::uint32_t>(static_cast<int>(cx) + d), cy, 0, 255, 0);
            put(cx, static_cast<std::uint32_t>(static_cast<int>(cy) + d), 0, 255, 0);
        }
    }
    return img;
}

}  // namespace cave
