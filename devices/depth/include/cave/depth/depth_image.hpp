#pragma once
// A read-only view of one depth image: millimetres, row-major from the top-left, 0 = no
// reading, with the intrinsics (pinhole and lens) that turn a pixel and its depth into a
// point.
#include <cstdint>
#include <span>

#include "cave/core/math.hpp"
#include "cave/hal/depth_frame_pool.hpp"

namespace cave {

struct DepthImage {
    std::span<const std::uint16_t> mm;
    std::uint32_t width = 0, height = 0;
    DepthIntrinsics intrinsics;

    static DepthImage of(const DepthFrame& f) { return {f.depth_mm, f.width, f.height, f.intrinsics}; }
    std::uint16_t at(std::uint32_t u, std::uint32_t v) const { return mm[static_cast<std::size_t>(v) * width + u]; }
    // The camera-frame point (x right, y down, z forward; metres) seen at pixel (u, v) with
    // z-depth z (the Kinect reports z, not the distance along the ray).
    // A distorted lens is undone first: the pixel is where the lens bent the ray to.
    vec3 unproject(float u, float v, float z) const { return intrinsics.unproject({u, v}, z); }
    // The pixel a camera-frame point is seen at, through the lens.
    vec2 project(vec3 p) const { return intrinsics.project(p); }
};

}  // namespace cave
