#include "cave/visuals/flame_flipbook.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <vector>

#include "cave/core/config.hpp"
#include "cave/core/rng.hpp"

namespace cave {

namespace {

// Value noise on an integer lattice that repeats every `period` cells in y (and, for the
// lattice's hash, in nothing else): smooth between lattice points (quintic fade).
class PeriodicNoise {
public:
    PeriodicNoise(std::uint64_t seed, int period_y) : seed_(seed), period_y_(period_y) {}
    double at(double x, double y) const {
        const double fx = std::floor(x), fy = std::floor(y);
        const int ix = static_cast<int>(fx), iy = static_cast<int>(fy);
        const double tx = fade(x - fx), ty = fade(y - fy);
        const double a = lattice(ix, iy), b = lattice(ix + 1, iy), c = lattice(ix, iy + 1), d = lattice(ix + 1, iy + 1);
        return (a + (b - a) * tx) + ((c + (d - c) * tx) - (a + (b - a) * tx)) * ty;  // -1..1
    }

private:
    static double fade(double t) { return t * t * t * (t * (t * 6 - 15) + 10); }
    double lattice(int x, int y) const {
        const int wy = ((y % period_y_) + period_y_) % period_y_;
        std::uint64_t h = seed_ ^ (static_cast<std::uint64_t>(static_cast<std::uint32_t>(x)) << 32) ^ static_cast<std::uint32_t>(wy);
        return static_cast<double>(splitmix64(h) >> 11) / static_cast<double>(1ull << 52) - 1.0;  // splitmix64 advances its copy
    }
    std::uint64_t seed_;
    int period_y_;
};

// Four octaves, each with the vertical period doubled with the frequency, so the sum
// repeats every `period` units in y whatever the octave.
double fbm(const PeriodicNoise* octaves, double x, double y) {
    double sum = 0, amplitude = 0.5, frequency = 1;
    for (int o = 0; o < 4; ++o) {
        sum += amplitude * octaves[o].at(x * frequency, y * frequency);
        amplitude *= 0.5;
        frequency *= 2;
    }
    return sum;  // about -1..1
}

// A flame's colours by heat: deep red, orange, yellow, white-yellow.
void ramp(double heat, double& r, double& g, double& b) {
    const double h = std::clamp(heat, 0.0, 1.0);
    r = std::min(1.0, 1.8 * h + 0.15);
    g = std::clamp(1.7 * h - 0.45, 0.0, 1.0);
    b = std::clamp(2.5 * h - 1.9, 0.0, 0.8);
}

double smoothstep(double a, double b, double x) {
    const double t = std::clamp((x - a) / (b - a), 0.0, 1.0);
    return t * t * (3 - 2 * t);
}

}  // namespace

ImageRgba8 make_flame_flipbook(const FlameFlipbookSpec& spec) {
    if (spec.columns == 0 || spec.rows == 0 || spec.frame_size < 8 || spec.frame_size > 1024 || spec.columns * spec.frame_size > 8192 ||
        spec.rows * spec.frame_size > 8192)
        throw std::invalid_argument("flame flip-book: 1 to 8192 / frame_size frames a side, frames of 8 to 1024 pixels");
    constexpr int base_period = 4;  // noise cells over the loop, at the first octave
    std::vector<PeriodicNoise> octaves;
    std::uint64_t seeds = spec.seed;
    for (int o = 0; o < 4; ++o) octaves.emplace_back(splitmix64(seeds), base_period << o);
    ImageRgba8 atlas;
    atlas.width = spec.columns * spec.frame_size;
    atlas.height = spec.rows * spec.frame_size;
    atlas.pixels.assign(std::size_t{atlas.width} * atlas.height * 4, 0);
    const std::uint32_t n = spec.frames();
    const double size = spec.frame_size;
    for (std::uint32_t f = 0; f < n; ++f) {
        const double phase = static_cast<double>(f) / n;  // 0..1 over the loop
        const double rise = phase * base_period;  // the noise scrolls up by one period per loop
        const std::uint32_t x0 = (f % spec.columns) * spec.frame_size, y0 = (f / spec.columns) * spec.frame_size;
        for (std::uint32_t py = 0; py < spec.frame_size; ++py) {
            for (std::uint32_t px = 0; px < spec.frame_size; ++px) {
                // u across (-1..1), v up from the base (0 at the bottom, 1 at the top).
                const double u = (px + 0.5) / size * 2 - 1, v = 1 - (py + 0.5) / size;
                // Turbulence grows with height: the flame's outline wavers most at its tips.
                const double sway = 0.3 * v * fbm(octaves.data(), u * 1.5 + 7.3, v * 2 + rise);
                const double lick = fbm(octaves.data(), u * 2.5, v * 3 + rise);
                const double x = u + sway;
                // The body: widest a sixth of the way up, narrowing to the top.
                const double half_width = 0.7 * std::pow(std::max(0.0, 1 - v), 0.6) * smoothstep(-0.08, 0.16, v) * (0.85 + 0.3 * lick);
                const double edge = 1 - smoothstep(0.35 * half_width, half_width + 0.05, std::abs(x));
                // Tongues: finer noise, rising twice as fast, tears the upper part apart.
                const double tongues = 0.5 + 0.5 * fbm(octaves.data(), x * 4 + 3.1, v * 5 + 2 * rise);
                const double torn = smoothstep(0.95 * v - 0.35, 0.95 * v - 0.05, tongues);
                double heat = edge * torn * (1.15 - 0.6 * v) * (0.8 + 0.4 * lick);
                // Nothing at the frame's edges: a sprite never shows its square.
                heat *= (1 - smoothstep(0.8, 0.98, std::abs(u))) * smoothstep(0.0, 0.05, v) * (1 - smoothstep(0.9, 1.0, v));
                const bool border = px == 0 || py == 0 || px + 1 == spec.frame_size || py + 1 == spec.frame_size;
                if (border) heat = 0;  // and its outermost pixels are air whatever the frame's size
                heat = std::clamp(heat, 0.0, 1.0);
                double r, g, b;
                ramp(heat, r, g, b);
                const double alpha = smoothstep(0.0, 0.55, heat);
                std::uint8_t* p = &atlas.pixels[(std::size_t{y0 + py} * atlas.width + x0 + px) * 4];
                p[0] = static_cast<std::uint8_t>(std::lround(255 * r * alpha));  // premultiplied: additive sprites add it as it is
                p[1] = static_cast<std::uint8_t>(std::lround(255 * g * alpha));
                p[2] = static_cast<std::uint8_t>(std::lround(255 * b * alpha));
                p[3] = static_cast<std::uint8_t>(std::lround(255 * alpha));
            }
        }
    }
    return atlas;
}

namespace {
// The generated texture beside the program, if it is there and of this layout.
std::optional<ImageRgba8> built_flipbook(const FlameFlipbookSpec& spec) {
    std::error_code ec;
    const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
    if (ec) return std::nullopt;
    const auto dir = exe.parent_path().parent_path() / "content" / "textures";
    if (!std::filesystem::exists(dir / "flames.png", ec) || !std::filesystem::exists(dir / "flames.json", ec)) return std::nullopt;
    try {
        const Json layout = load_json_file(dir / "flames.json").root;
        if (layout.value("columns", 0u) != spec.columns || layout.value("rows", 0u) != spec.rows ||
            layout.value("frame_size", 0u) != spec.frame_size || layout.value("seed", std::uint64_t{0}) != spec.seed)
            return std::nullopt;
        ImageRgba8 image = read_png(dir / "flames.png");
        if (image.width != spec.columns * spec.frame_size || image.height != spec.rows * spec.frame_size) return std::nullopt;
        return image;
    } catch (const std::exception&) {
        return std::nullopt;  // a damaged file: made again below
    }
}
}  // namespace

TextureHandle add_flame_flipbook(AssetStore& assets, const FlameFlipbookSpec& spec) {
    std::optional<ImageRgba8> image = built_flipbook(spec);
    if (!image) image = make_flame_flipbook(spec);
    Texture t;
    t.name = "flames";
    t.width = static_cast<int>(image->width);
    t.height = static_cast<int>(image->height);
    t.rgba = std::move(image->pixels);
    return assets.add(std::move(t));
}

ImageRgba8 flipbook_frame(const ImageRgba8& atlas, const FlameFlipbookSpec& spec, std::uint32_t frame) {
    if (frame >= spec.frames()) throw std::out_of_range("flip-book frame out of range");
    return crop_image(atlas, (frame % spec.columns) * spec.frame_size, (frame / spec.columns) * spec.frame_size, spec.frame_size, spec.frame_size);
}

}  // namespace cave
