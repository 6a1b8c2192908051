#pragma once
// What a Kinect v1 does to the true depth of a scene, for the synthetic depth camera:
//   - a systematic error growing with distance and away from the image centre, shaped
//     like Avetisyan et al.'s Table 1 (-9..183 mm over a checkerboard at ~2 m whose
//     corners run from near the centre to the lower-left corner);
//   - disparity quantisation (1/8 pixel steps of a 7.5 cm baseline, 580 px focal length:
//     2.9 mm at 1 m, 12 mm at 2 m, 26 mm at 3 m) and Gaussian noise ~1.2 mm (z/1 m)^2;
//   - missing readings: the near and far range limits, single-pixel dropouts, the
//     projector's shadow at depth edges, and, for the paper's dark scenes (sec. 5.1),
//     clumped dropouts over the image.
// Deterministic under its random generator.
#include <cstdint>
#include <span>

#include "cave/core/rng.hpp"
#include "cave/hal/depth_frame_pool.hpp"

namespace cave {

struct DepthSensorModel {
    float min_range_m = 0.5f, max_range_m = 6.0f;
    float systematic_scale = 1.0f;  // 1: the paper's magnitude; 0: none
    float noise_scale = 1.0f;  // 0: no noise
    bool quantise = true;
    float focal_px = 580.0f, baseline_m = 0.075f, subpixel = 8.0f;
    float dropout = 0.002f;  // probability of a single missing pixel
    float edge_dropout = 0.5f;  // probability of a missing pixel at a depth edge
    float dark = 0.0f;  // 0..1: share of 16x16 blocks missing (a dark scene)
};

// The systematic error (measured minus true, mm) at pixel (u, v) for a true z-depth.
float systematic_error_mm(float u, float v, float z_m, const DepthIntrinsics& k, const DepthSensorModel& m = {});

// One pixel's reading (no edge or dark-scene losses, which need the image): the
// systematic error, noise and quantisation of the model; 0 for no reading.
std::uint16_t sensor_reading_mm(float u, float v, float true_z_m, const DepthIntrinsics& k, const DepthSensorModel& model, Pcg32& rng);

// True z-depth in metres (width * height, 0 or negative where nothing is seen) -> the
// sensor's millimetres (0 = no reading).
void apply_sensor_model(std::span<const float> true_z_m, std::uint32_t width, std::uint32_t height, const DepthIntrinsics& k,
                        const DepthSensorModel& model, Pcg32& rng, std::span<std::uint16_t> out_mm);

}  // namespace cave
