#include "cave/visuals/depth_picture.hpp"

#include <algorithm>
#include <cmath>

namespace cave {

ImageRgba8 depth_picture(const DepthImage& frame, std::span<const HeadDetection> heads) {
    ImageRgba8 img{frame.width, frame.height, std::vector<std::uint8_t>(static_cast<std::size_t>(frame.width) * frame.height * 4, 0)};
    std::uint16_t lo = 0xFFFF, hi = 0;
    for (std::uint16_t d : frame.mm)
        if (d) lo = std::min(lo, d), hi = std::max(hi, d);
    const float range = hi > lo ? static_cast<float>(hi - lo) : 1.0f;
    for (std::size_t i = 0; i < frame.mm.size(); ++i) {
        std::uint8_t* px = &img.pixels[i * 4];
        px[3] = 255;
        if (!frame.mm[i]) continue;
        const auto g = static_cast<std::uint8_t>(230.0f - 180.0f * static_cast<float>(frame.mm[i] - lo) / range);
        px[0] = px[1] = px[2] = g;
    }
    auto plot = [&](int x, int y, const std::uint8_t(&c)[3]) {
        if (x < 0 || y < 0 || x >= static_cast<int>(frame.width) || y >= static_cast<int>(frame.height)) return;
        std::uint8_t* px = &img.pixels[(static_cast<std::size_t>(y) * frame.width + static_cast<std::size_t>(x)) * 4];
        px[0] = c[0], px[1] = c[1], px[2] = c[2];
    };
    for (std::size_t k = heads.size(); k-- > 0;) {
        const HeadDetection& h = heads[k];
        static const std::uint8_t best[3] = {40, 220, 60}, other[3] = {240, 200, 40};
        const auto& colour = k == 0 ? best : other;
        const float r = 0.1f * frame.intrinsics.fx / std::max(h.position.z, 0.1f);
        for (int a = 0; a < 720; ++a) {
            const float t = static_cast<float>(a) * 3.14159265f / 360.0f;
            for (float w = -1.0f; w <= 1.0f; w += 1.0f)
                plot(static_cast<int>(std::lround(h.pixel.x + (r + w) * std::cos(t))),
                     static_cast<int>(std::lround(h.pixel.y + (r + w) * std::sin(t))), colour);
        }
        for (int d = -4; d <= 4; ++d) {
            plot(static_cast<int>(h.pixel.x) + d, static_cast<int>(h.pixel.y), colour);
            plot(static_cast<int>(h.pixel.x), static_cast<int>(h.pixel.y) + d, colour);
        }
    }
    return img;
}

}  // namespace cave
