#include "cave/depth/sensor_model.hpp"

#include <algorithm>
#include <cmath>

namespace cave {

float systematic_error_mm(float u, float v, float z_m, const DepthIntrinsics& k, const DepthSensorModel& m) {
    // Table 1 at ~2 m: about -10 mm at the centre, +75 mm 150 px out, +183 mm 284 px out
    // (the lower-left corner); growing with the square of the distance like the disparity
    // error it comes from.
    const float r = std::hypot(u - k.cx, v - k.cy);
    const float at_2m = -10.0f + 0.45f * r + 0.0008f * r * r;
    return m.systematic_scale * at_2m * (z_m * 0.5f) * (z_m * 0.5f);
}

std::uint16_t sensor_reading_mm(float u, float v, float z, const DepthIntrinsics& k, const DepthSensorModel& model, Pcg32& rng) {
    if (!(z >= model.min_range_m) || z > model.max_range_m) return 0;
    float measured = z + 0.001f * systematic_error_mm(u, v, z, k, model);
    if (model.noise_scale > 0.0f) measured += static_cast<float>(rng.normal()) * model.noise_scale * 0.0012f * z * z;
    if (model.quantise && measured > 0.0f) {
        const float fb = model.focal_px * model.baseline_m;
        const float disparity = std::round(fb / measured * model.subpixel) / model.subpixel;
        measured = disparity > 0.0f ? fb / disparity : 0.0f;
    }
    const float mm = std::round(measured * 1000.0f);
    return mm >= 1.0f && mm <= 65535.0f ? static_cast<std::uint16_t>(mm) : 0;
}

void apply_sensor_model(std::span<const float> true_z_m, std::uint32_t width, std::uint32_t height, const DepthIntrinsics& k,
                        const DepthSensorModel& model, Pcg32& rng, std::span<std::uint16_t> out_mm) {
    auto z_at = [&](std::uint32_t u, std::uint32_t v) { return true_z_m[static_cast<std::size_t>(v) * width + u]; };
    for (std::uint32_t v = 0; v < height; ++v) {
        for (std::uint32_t u = 0; u < width; ++u) {
            const std::size_t i = static_cast<std::size_t>(v) * width + u;
            const float z = true_z_m[i];
            out_mm[i] = 0;
            if (!(z >= model.min_range_m) || z > model.max_range_m) continue;
            if (model.dropout > 0.0f && rng.uniform_float() < model.dropout) continue;
            if (model.edge_dropout > 0.0f) {
                // A neighbour much farther: this pixel is on an occluding edge the projector
                // shadows (the Kinect loses such pixels on one side of every object).
                const float limit = 0.05f * z;
                const bool edge = (u + 1 < width && z_at(u + 1, v) - z > limit) || (u > 0 && z_at(u - 1, v) - z > limit);
                if (edge && rng.uniform_float() < model.edge_dropout) continue;
            }
            out_mm[i] = sensor_reading_mm(static_cast<float>(u), static_cast<float>(v), z, k, model, rng);
        }
    }
    if (model.dark > 0.0f) {
        // Clumped losses: whole 16 x 16 blocks missing.
        for (std::uint32_t by = 0; by < height; by += 16)
            for (std::uint32_t bx = 0; bx < width; bx += 16)
                if (rng.uniform_float() < model.dark)
                    for (std::uint32_t v = by; v < std::min(by + 16, height); ++v)
                        for (std::uint32_t u = bx; u < std::min(bx + 16, width); ++u) out_mm[static_cast<std::size_t>(v) * width + u] = 0;
    }
}

}  // namespace cave
