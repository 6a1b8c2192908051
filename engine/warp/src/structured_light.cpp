#include "cave/warp/structured_light.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace cave {

namespace {

std::uint32_t bits_for(std::uint32_t n) {
    std::uint32_t b = 0;
    while ((1u << b) < n) ++b;
    return std::max(b, 1u);
}

std::uint32_t gray(std::uint32_t v) { return v ^ (v >> 1); }

std::uint32_t from_gray(std::uint32_t g) {
    std::uint32_t v = g;
    for (std::uint32_t shift = 1; shift < 32; shift <<= 1) v ^= v >> shift;
    return v;
}

int level(const ImageRgba8& img, std::size_t i) {
    const std::uint8_t* p = &img.pixels[i * 4];
    return (p[0] + 2 * p[1] + p[2]) / 4;  // the photograph's brightness
}

// City-block distance (pixels) from each lit pixel of `lit` to the nearest unlit one (or the border).
std::vector<float> distance_to_edge(const std::vector<bool>& lit, std::uint32_t w, std::uint32_t h) {
    const float far = static_cast<float>(w + h);
    std::vector<float> d(lit.size());
    for (std::size_t i = 0; i < lit.size(); ++i) d[i] = lit[i] ? far : 0.0f;
    const auto at = [&](std::uint32_t x, std::uint32_t y) -> float& { return d[std::size_t{y} * w + x]; };
    for (std::uint32_t y = 0; y < h; ++y)
        for (std::uint32_t x = 0; x < w; ++x) {
            float& v = at(x, y);
            if (v == 0.0f) continue;
            v = std::min({v, x > 0 ? at(x - 1, y) + 1.0f : 1.0f, y > 0 ? at(x, y - 1) + 1.0f : 1.0f});
        }
    for (std::uint32_t y = h; y-- > 0;)
        for (std::uint32_t x = w; x-- > 0;) {
            float& v = at(x, y);
            if (v == 0.0f) continue;
            v = std::min({v, x + 1 < w ? at(x + 1, y) + 1.0f : 1.0f, y + 1 < h ? at(x, y + 1) + 1.0f : 1.0f});
        }
    return d;
}

}  // namespace

GrayCodeSet gray_code_set(std::uint32_t width, std::uint32_t height) {
    if (width == 0 || height == 0) throw std::invalid_argument("gray_code_set: a projector of no pixels");
    return {width, height, bits_for(width), bits_for(height)};
}

ImageRgba8 gray_code_pattern(const GrayCodeSet& set, std::size_t index) {
    if (index >= set.count()) throw std::out_of_range("gray_code_pattern: pattern " + std::to_string(index));
    ImageRgba8 img;
    img.width = set.width;
    img.height = set.height;
    img.pixels.assign(std::size_t{set.width} * set.height * 4, 255);
    for (std::uint32_t y = 0; y < set.height; ++y)
        for (std::uint32_t x = 0; x < set.width; ++x) {
            bool on = index == 0;
            if (index >= 2) {
                const std::size_t k = (index - 2) / 2;
                const bool inverse = (index - 2) % 2 == 1;
                const bool columns = k < set.column_bits;
                const std::uint32_t bit = columns ? set.column_bits - 1 - static_cast<std::uint32_t>(k)
                                                  : set.row_bits - 1 - static_cast<std::uint32_t>(k - set.column_bits);
                on = ((gray(columns ? x : y) >> bit) & 1u) != inverse;
            }
            std::uint8_t* p = &img.pixels[(std::size_t{y} * set.width + x) * 4];
            p[0] = p[1] = p[2] = on ? 255 : 0;
        }
    return img;
}

DecodedMap decode_gray_code(const GrayCodeSet& set, std::span<const ImageRgba8> photos, int min_contrast) {
    if (photos.size() != set.count())
        throw std::invalid_argument("decode_gray_code: " + std::to_string(photos.size()) + " photographs for " + std::to_string(set.count()) +
                                    " patterns");
    DecodedMap m;
    m.width = photos[0].width;
    m.height = photos[0].height;
    for (const ImageRgba8& p : photos)
        if (p.width != m.width || p.height != m.height) throw std::invalid_argument("decode_gray_code: photographs of different sizes");
    const std::size_t n = std::size_t{m.width} * m.height;
    m.column.assign(n, -1);
    m.row.assign(n, -1);
    for (std::size_t i = 0; i < n; ++i) {
        if (level(photos[0], i) - level(photos[1], i) < min_contrast) continue;
        // Each bit as the brighter of pattern and inverse. A pixel on a stripe's edge sees
        // both about alike and may take either side: a Gray code's neighbours differ in that
        // one bit, so it decodes to one of the two projector pixels it straddles.
        std::uint32_t code[2] = {0, 0};
        for (std::uint32_t k = 0; k < set.column_bits + set.row_bits; ++k) {
            const int on = level(photos[2 + 2 * k], i), off = level(photos[3 + 2 * k], i);
            const std::size_t axis = k < set.column_bits ? 0 : 1;
            code[axis] = code[axis] << 1 | (on > off ? 1u : 0u);
        }
        const std::uint32_t column = from_gray(code[0]), row = from_gray(code[1]);
        if (column >= set.width || row >= set.height) continue;
        m.column[i] = static_cast<std::int32_t>(column);
        m.row[i] = static_cast<std::int32_t>(row);
    }
    return m;
}

CameraRect covered_rect(std::span<const DecodedMap> maps) {
    if (maps.empty()) return {};
    const std::uint32_t w = maps[0].width, h = maps[0].height;
    std::vector<bool> lit(std::size_t{w} * h, false);
    for (const DecodedMap& m : maps)
        for (std::size_t i = 0; i < lit.size(); ++i) lit[i] = lit[i] || m.lit(i);
    std::int32_t x0 = static_cast<std::int32_t>(w), y0 = static_cast<std::int32_t>(h), x1 = -1, y1 = -1;
    for (std::uint32_t y = 0; y < h; ++y)
        for (std::uint32_t x = 0; x < w; ++x)
            if (lit[std::size_t{y} * w + x]) {
                x0 = std::min(x0, static_cast<std::int32_t>(x)), x1 = std::max(x1, static_cast<std::int32_t>(x));
                y0 = std::min(y0, static_cast<std::int32_t>(y)), y1 = std::max(y1, static_cast<std::int32_t>(y));
            }
    if (x1 < x0) return {};
    // Shrink the side with the most unlit pixels on it until every side is wholly lit.
    const auto unlit_row = [&](std::int32_t y) {
        int n = 0;
        for (std::int32_t x = x0; x <= x1; ++x) n += !lit[static_cast<std::size_t>(y) * w + static_cast<std::size_t>(x)];
        return n;
    };
    const auto unlit_column = [&](std::int32_t x) {
        int n = 0;
        for (std::int32_t y = y0; y <= y1; ++y) n += !lit[static_cast<std::size_t>(y) * w + static_cast<std::size_t>(x)];
        return n;
    };
    while (x0 < x1 && y0 < y1) {
        const int top = unlit_row(y0), bottom = unlit_row(y1), left = unlit_column(x0), right = unlit_column(x1);
        const int worst = std::max({top, bottom, left, right});
        if (worst == 0) break;
        if (worst == top) ++y0;
        else if (worst == bottom) --y1;
        else if (worst == left) ++x0;
        else --x1;
    }
    // Pixel edges: the rectangle covers the lit pixels' whole area; one pixel in from each
    // side, so its border is lit too when projectors' edges are soft.
    return {static_cast<float>(x0 + 1), static_cast<float>(y0 + 1), static_cast<float>(x1 - x0 - 1), static_cast<float>(y1 - y0 - 1)};
}

WarpMap warp_from_gray_code(const DecodedMap& map, const GrayCodeSet& set, CameraRect content, std::uint32_t columns, std::uint32_t rows) {
    // Each projector pixel's camera position: the centroid of the camera pixels that saw it.
    const std::size_t np = std::size_t{set.width} * set.height;
    std::vector<double> sx(np, 0.0), sy(np, 0.0), n(np, 0.0);
    for (std::uint32_t y = 0; y < map.height; ++y)
        for (std::uint32_t x = 0; x < map.width; ++x) {
            const std::size_t i = std::size_t{y} * map.width + x;
            if (!map.lit(i)) continue;
            const std::size_t p = static_cast<std::size_t>(map.row[i]) * set.width + static_cast<std::size_t>(map.column[i]);
            sx[p] += x + 0.5, sy[p] += y + 0.5, n[p] += 1.0;
        }
    WarpMap warp;
    warp.columns = columns;
    warp.rows = rows;
    const float nothing = std::numeric_limits<float>::quiet_NaN();
    const int radius = static_cast<int>(std::ceil(
        std::max(static_cast<float>(set.width) / static_cast<float>(columns - 1), static_cast<float>(set.height) / static_cast<float>(rows - 1))));
    for (std::uint32_t j = 0; j < rows; ++j)
        for (std::uint32_t i = 0; i < columns; ++i) {
            // The node at this place of the projector's output (pixel units, edges at 0 and W).
            const double px = static_cast<double>(i) / (columns - 1) * set.width, py = static_cast<double>(j) / (rows - 1) * set.height;
            // Least squares: camera = A (p - node) + b over the decoded projector pixels near it.
            double s[3][3] = {}, bx[3] = {}, by[3] = {};
            int samples = 0;
            for (int dy = -radius; dy <= radius; ++dy)
                for (int dx = -radius; dx <= radius; ++dx) {
                    const int qx = static_cast<int>(std::floor(px)) + dx, qy = static_cast<int>(std::floor(py)) + dy;
                    if (qx < 0 || qy < 0 || qx >= static_cast<int>(set.width) || qy >= static_cast<int>(set.height)) continue;
                    const std::size_t q = static_cast<std::size_t>(qy) * set.width + static_cast<std::size_t>(qx);
                    if (n[q] == 0.0) continue;
                    const double f[3] = {qx + 0.5 - px, qy + 0.5 - py, 1.0};
                    for (int a = 0; a < 3; ++a) {
                        for (int b = 0; b < 3; ++b) s[a][b] += f[a] * f[b];
                        bx[a] += f[a] * sx[q] / n[q];
                        by[a] += f[a] * sy[q] / n[q];
                    }
                    ++samples;
                }
            vec2 uv(nothing);
            // Solved by Cramer's rule; too few or degenerate samples leave the node dark.
            const double det = s[0][0] * (s[1][1] * s[2][2] - s[1][2] * s[2][1]) - s[0][1] * (s[1][0] * s[2][2] - s[1][2] * s[2][0]) +
                               s[0][2] * (s[1][0] * s[2][1] - s[1][1] * s[2][0]);
            if (samples >= 6 && std::abs(det) > 1e-6) {
                const auto solve_b = [&](const double(&r)[3]) {  // the constant term: the camera position at the node
                    const double d2 = s[0][0] * (s[1][1] * r[2] - r[1] * s[2][1]) - s[0][1] * (s[1][0] * r[2] - r[1] * s[2][0]) +
                                      r[0] * (s[1][0] * s[2][1] - s[1][1] * s[2][0]);
                    return d2 / det;
                };
                const double cx = solve_b(bx), cy = solve_b(by);
                uv = vec2(static_cast<float>((cx - static_cast<double>(content.x)) / static_cast<double>(content.width)),
                          static_cast<float>((cy - static_cast<double>(content.y)) / static_cast<double>(content.height)));
            }
            warp.points.push_back(uv);
        }
    return warp;
}

BlendMask blend_from_gray_code(std::span<const DecodedMap> maps, std::size_t self, const WarpMap& warp, CameraRect content) {
    const std::uint32_t w = maps[0].width, h = maps[0].height;
    std::vector<std::vector<float>> distance;
    for (const DecodedMap& m : maps) {
        std::vector<bool> lit(std::size_t{w} * h);
        for (std::size_t i = 0; i < lit.size(); ++i) lit[i] = m.lit(i);
        // From a few pixels in: a projector's warp fades to nothing at its very edge (too few
        // decoded pixels for a fit there), so its share of the light ends before that.
        std::vector<float> d = distance_to_edge(lit, w, h);
        for (float& v : d) v = std::max(0.0f, v - 6.0f);
        distance.push_back(std::move(d));
    }
    BlendMask b;
    b.columns = warp.columns;
    b.rows = warp.rows;
    for (const vec2& uv : warp.points) {
        float weight = 0.0f;
        if (std::isfinite(uv.x) && std::isfinite(uv.y)) {
            const float cx = content.x + uv.x * content.width, cy = content.y + uv.y * content.height;
            // Beyond the camera's view (a node just outside the content): as at its border, so the
            // blend does not fade across the content's edge.
            const auto x = std::clamp(static_cast<std::int32_t>(std::floor(cx)), 0, static_cast<std::int32_t>(w) - 1);
            const auto y = std::clamp(static_cast<std::int32_t>(std::floor(cy)), 0, static_cast<std::int32_t>(h) - 1);
            {
                const std::size_t i = static_cast<std::size_t>(y) * w + static_cast<std::size_t>(x);
                float total = 0.0f;
                for (const auto& d : distance) total += d[i];
                // Its own light there (it lights the node) even where the decoding missed a pixel.
                const float mine = std::max(distance[self][i], total > 0.0f ? 0.0f : 1.0f);
                weight = total > 0.0f ? mine / total : 1.0f;
            }
        }
        b.weights.push_back(std::clamp(weight, 0.0f, 1.0f));
    }
    return b;
}

}  // namespace cave
