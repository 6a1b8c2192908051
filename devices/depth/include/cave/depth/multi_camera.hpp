#pragma once
// More than one depth camera in the CAVE: each camera's pose from the tracked checkerboard
// it sees (the tracker says where the corners are, the camera measures them in 3-D: the
// rigid motion between the two point sets, Kabsch / Umeyama without scale), the pose
// between two cameras from those, and one head estimate fused from each camera's tracker.
#include <optional>
#include <span>
#include <vector>

#include "cave/depth/camera_pose.hpp"
#include "cave/depth/head_tracker.hpp"

namespace cave {

struct PoseFit {
    CameraPose pose;  // camera -> tracker (CAVE) frame
    float rms_m = 0.0f;  // residual of the fitted points
    std::size_t points = 0;
};

// The camera pose mapping `in_camera[i]` onto `in_cave[i]` (camera -> CAVE) best in the
// least-squares sense; none with fewer than 3 points or when they are collinear.
std::optional<PoseFit> fit_camera_pose(std::span<const vec3> in_camera, std::span<const vec3> in_cave);

// Camera b's pose in camera a's frame, from both cameras' poses in the CAVE.
CameraPose relative_pose(const CameraPose& a, const CameraPose& b);

// One head from several cameras' estimates (CAVE frame): the confidence-weighted mean of
// those detected this frame that agree (within `agree_m` of the most confident one);
// if none was detected, the most confident estimate (holding or fading) as it is.
HeadEstimate fuse_heads(std::span<const HeadEstimate> estimates, float agree_m = 0.15f);

}  // namespace cave
