#pragma once
// A camera's intrinsics with lens distortion: the pinhole (fx, fy, cx, cy, in pixels) and
// the Brown-Conrady model with OpenCV's five coefficients (radial k1, k2, k3; tangential p1,
// p2). What `cave calibrate-intrinsics` writes, and what turns a measured pixel back into
// the pinhole pixel of the same ray before a depth pixel is unprojected.
#include <optional>
#include <string>

#include "cave/core/config.hpp"
#include "cave/core/math.hpp"

namespace cave {

struct LensModel {
    float fx = 1.0f, fy = 1.0f, cx = 0.0f, cy = 0.0f;
    float k1 = 0.0f, k2 = 0.0f, p1 = 0.0f, p2 = 0.0f, k3 = 0.0f;

    bool distorted() const { return k1 != 0.0f || k2 != 0.0f || p1 != 0.0f || p2 != 0.0f || k3 != 0.0f; }
    // Normalised image coordinates (x/z, y/z) as the lens bends them.
    vec2 distort_normalised(vec2 ideal) const;
    // The pixel a camera-frame point (x right, y down, z forward) is seen at.
    vec2 project(vec3 p) const;
    // The pinhole pixel of the ray a measured pixel saw (the distortion inverted by fixed-
    // point iteration, as OpenCV's undistortPoints does; converges for real lenses' amounts).
    vec2 undistort(vec2 pixel) const;
};

// {"fx", "fy", "cx", "cy", "distortion": [k1, k2, p1, p2, k3]} (distortion optional).
LensModel read_lens_model(const ConfigNode& node);
Json lens_model_json(const LensModel& lens);

}  // namespace cave
