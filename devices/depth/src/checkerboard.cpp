#include "cave/depth/checkerboard.hpp"

#include <cmath>

namespace cave {

std::vector<vec3> checkerboard_corners(const Checkerboard& board, const TrackedBoardPose& pose) {
    const vec3 rotated_centre = pose.rotation * pose.centre;  // eq. 1
    const mat3 back = glm::inverse(pose.rotation);
    std::vector<vec3> corners;
    corners.reserve(static_cast<std::size_t>(board.w) * board.h);
    const auto half_w = static_cast<float>(board.w / 2), half_h = static_cast<float>(board.h / 2);
    for (std::uint32_t i = 0; i < board.w * board.h; ++i) {
        const vec3 rotated{rotated_centre.x + (static_cast<float>(i % board.w) - half_w) * board.alpha_m,  // eq. 2
                           rotated_centre.y + (half_h - static_cast<float>(i / board.w)) * board.alpha_m,  // eq. 3
                           rotated_centre.z};  // eq. 4
        corners.push_back(back * rotated);  // eq. 5
    }
    return corners;
}

std::vector<vec3> corners_in_camera(const std::vector<vec3>& corners, const TrackerToCamera& extrinsics) {
    std::vector<vec3> out;
    out.reserve(corners.size());
    for (const vec3& c : corners) out.push_back(extrinsics.rotation * c + extrinsics.translation);  // eq. 6
    return out;
}

float corner_distance(vec3 c) { return std::sqrt(c.x * c.x + c.y * c.y + c.z * c.z); }  // eq. 7

float distance_to_z(vec2 pixel, float distance_m, const DepthIntrinsics& k) {
    return distance_m / glm::length(k.ray(pixel));  // the ray has z = 1
}

vec2 ir_to_depth_pixel(vec2 ir_pixel) { return ir_pixel + vec2{5.0f, 4.0f}; }

std::vector<DepthObservation> observe_corners(const std::vector<vec3>& corners_camera, const DepthFrame& frame) {
    std::vector<DepthObservation> out;
    const DepthIntrinsics& k = frame.intrinsics;
    for (const vec3& c : corners_camera) {
        if (c.z <= 0.0f) continue;
        const vec2 px = k.project(c);
        const long u = std::lround(px.x), v = std::lround(px.y);
        if (u < 0 || v < 0 || u >= static_cast<long>(frame.width) || v >= static_cast<long>(frame.height)) continue;
        const std::uint16_t mm = frame.depth_mm[static_cast<std::size_t>(v) * frame.width + static_cast<std::size_t>(u)];
        if (!mm) continue;
        out.push_back({vec2{static_cast<float>(u), static_cast<float>(v)}, static_cast<float>(mm), corner_distance(c)});
    }
    return out;
}

}  // namespace cave
