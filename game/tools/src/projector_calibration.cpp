#include "cave/tools/projector_calibration.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "cave/render/image.hpp"

namespace cave {

namespace {

float luminance(const ImageRgba8& img, std::uint32_t x, std::uint32_t y) {
    const std::uint8_t* p = img.at(x, y);
    return (srgb_to_linear(p[0]) + 2.0f * srgb_to_linear(p[1]) + srgb_to_linear(p[2])) / 4.0f;
}

// A line fitted to points (t, c): the largest distance of a c from it.
double worst_from_fit(const std::vector<std::pair<double, double>>& points) {
    if (points.size() < 2) return 0.0;
    double st = 0, sc = 0, stt = 0, stc = 0;
    for (const auto& [t, c] : points) st += t, sc += c, stt += t * t, stc += t * c;
    const double n = static_cast<double>(points.size());
    const double slope = (n * stc - st * sc) / (n * stt - st * st), offset = (sc - slope * st) / n;
    double worst = 0.0;
    for (const auto& [t, c] : points) worst = std::max(worst, std::abs(c - (slope * t + offset)));
    return worst;
}

}  // namespace

std::string photo_name(std::size_t projector, std::size_t pattern) {
    char name[64];
    std::snprintf(name, sizeof name, "p%zu-%02zu.png", projector, pattern);
    return name;
}

ProjectorCalibration calibrate_from_photos(const std::filesystem::path& photos, const std::vector<GrayCodeSet>& sets, std::uint32_t columns,
                                           std::uint32_t rows) {
    std::vector<DecodedMap> maps;
    ProjectorCalibration c;
    for (std::size_t k = 0; k < sets.size(); ++k) {
        std::vector<ImageRgba8> shots;
        for (std::size_t i = 0; i < sets[k].count(); ++i) {
            const std::filesystem::path file = photos / photo_name(k, i);
            if (!std::filesystem::exists(file))
                throw std::runtime_error(file.string() + ": no such photograph (projector " + std::to_string(k) + ", pattern " + std::to_string(i) +
                                         " of " + std::to_string(sets[k].count()) + ")");
            shots.push_back(read_png(file));
            if (shots.back().width != shots.front().width || shots.back().height != shots.front().height)
                throw std::runtime_error(file.string() + ": " + std::to_string(shots.back().width) + "x" + std::to_string(shots.back().height) +
                                         ", the first photograph is " + std::to_string(shots.front().width) + "x" +
                                         std::to_string(shots.front().height));
        }
        maps.push_back(decode_gray_code(sets[k], shots));
        c.decoded_pixels.push_back(
            static_cast<std::uint32_t>(std::count_if(maps.back().column.begin(), maps.back().column.end(), [](std::int32_t v) { return v >= 0; })));
        if (c.decoded_pixels.back() == 0)
            throw std::runtime_error("projector " + std::to_string(k) + ": no camera pixel decoded (is the projector on, and in the camera's view?)");
        if (maps.back().width != maps.front().width || maps.back().height != maps.front().height)
            throw std::runtime_error("projector " + std::to_string(k) + "'s photographs are another size than projector 0's");
    }
    c.content = covered_rect(maps);
    if (!(c.content.width >= 8.0f && c.content.height >= 8.0f))
        throw std::runtime_error("the projectors light no rectangle of the camera's view of 8 x 8 pixels or more (" +
                                 std::to_string(c.content.width) + " x " + std::to_string(c.content.height) + ")");
    for (std::size_t k = 0; k < sets.size(); ++k) {
        ScreenCorrection s;
        s.source = "cave calibrate-projector, projector " + std::to_string(k);
        s.warp = warp_from_gray_code(maps[k], sets[k], c.content, columns, rows);
        if (sets.size() > 1) s.blend = blend_from_gray_code(maps, k, *s.warp, c.content);
        c.projectors.push_back(std::move(s));
    }
    return c;
}

ImageRgba8 straight_grid(std::uint32_t width, std::uint32_t height, std::uint32_t thickness) {
    ImageRgba8 img;
    img.width = width;
    img.height = height;
    img.pixels.assign(std::size_t{width} * height * 4, 0);
    for (std::size_t i = 3; i < img.pixels.size(); i += 4) img.pixels[i] = 255;
    const auto paint = [&](std::uint32_t x, std::uint32_t y) {
        std::uint8_t* p = &img.pixels[(std::size_t{y} * width + x) * 4];
        p[0] = p[1] = p[2] = 255;
    };
    for (int k = 1; k < 8; ++k) {
        // Centred on k/8 of the way: the line's pixels straddle it.
        const double cx = static_cast<double>(width) * k / 8.0, cy = static_cast<double>(height) * k / 8.0;
        for (std::uint32_t y = 0; y < height; ++y)
            for (std::uint32_t x = 0; x < width; ++x)
                if (std::abs(x + 0.5 - cx) < thickness / 2.0 || std::abs(y + 0.5 - cy) < thickness / 2.0) paint(x, y);
    }
    return img;
}

Straightness measure_straightness(const ImageRgba8& photo, CameraRect content) {
    struct {
        double x, y, width, height;
    } r{content.x, content.y, content.width, content.height};
    Straightness s;
    const double margin = 4.0, window = 5.0;
    for (int k = 1; k < 8; ++k) {
        for (const bool vertical : {true, false}) {
            // Where the line should be, and the crossing lines to keep away from.
            const double expected = vertical ? r.x + r.width * k / 8.0 : r.y + r.height * k / 8.0;
            std::vector<std::pair<double, double>> centres;
            const double along0 = (vertical ? r.y : r.x) + margin, along1 = (vertical ? r.y + r.height : r.x + r.width) - margin;
            for (double t = std::floor(along0) + 0.5; t < along1; t += 1.0) {
                bool near_crossing = false;
                for (int j = 1; j < 8; ++j) {
                    const double crossing = vertical ? r.y + r.height * j / 8.0 : r.x + r.width * j / 8.0;
                    near_crossing = near_crossing || std::abs(t - crossing) < window + 2.0;
                }
                if (near_crossing) continue;
                // The line's light above the dark between lines (the screen's ambient light).
                std::vector<std::pair<double, double>> across;
                for (double c = std::floor(expected - window) + 0.5; c <= expected + window; c += 1.0) {
                    const auto px = static_cast<std::int64_t>(vertical ? c : t), py = static_cast<std::int64_t>(vertical ? t : c);
                    if (px < 0 || py < 0 || px >= static_cast<std::int64_t>(photo.width) || py >= static_cast<std::int64_t>(photo.height)) continue;
                    across.emplace_back(c, luminance(photo, static_cast<std::uint32_t>(px), static_cast<std::uint32_t>(py)));
                }
                double dark = 1.0, sum = 0.0, weighted = 0.0;
                for (const auto& [c, l] : across) dark = std::min(dark, l);
                for (const auto& [c, l] : across) sum += l - dark, weighted += (l - dark) * c;
                if (sum < 0.05) continue;  // the line not there (outside what is lit)
                centres.emplace_back(t, weighted / sum);
                s.worst_offset_px = std::max(s.worst_offset_px, std::abs(weighted / sum - expected));
            }
            s.worst_px = std::max(s.worst_px, worst_from_fit(centres));
            s.samples += centres.size();
            ++s.lines;
        }
    }
    return s;
}

double light_spread(const ImageRgba8& photo, CameraRect r, float margin) {
    double lo = 1e9, hi = 0.0, sum = 0.0;
    std::size_t n = 0;
    for (std::uint32_t y = 0; y < photo.height; ++y)
        for (std::uint32_t x = 0; x < photo.width; ++x) {
            const float cx = static_cast<float>(x) + 0.5f, cy = static_cast<float>(y) + 0.5f;
            if (cx < r.x + margin || cy < r.y + margin || cx > r.x + r.width - margin || cy > r.y + r.height - margin) continue;
            const double l = luminance(photo, x, y);
            lo = std::min(lo, l), hi = std::max(hi, l), sum += l, ++n;
        }
    return n && sum > 0.0 ? (hi - lo) / (sum / static_cast<double>(n)) : 0.0;
}

}  // namespace cave
