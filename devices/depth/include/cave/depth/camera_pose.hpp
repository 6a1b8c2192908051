#pragma once
// Where a depth camera sits in the CAVE. Camera frame as in computer vision: x right,
// y down, z forward (the optical axis), metres; the CAVE frame is the display rig's
// (origin on the floor at the cube's centre, y up, the centre wall at z = -1.25).
#include <filesystem>

#include "cave/core/config.hpp"
#include "cave/core/math.hpp"

namespace cave {

struct CameraPose {
    mat3 rotation{1.0f};  // camera axes in CAVE coordinates (columns: right, down, forward)
    vec3 position{0.0f};  // the camera's optical centre in the CAVE, m

    vec3 to_cave(vec3 p_camera) const { return rotation * p_camera + position; }
    vec3 direction_to_camera(vec3 d_cave) const { return glm::transpose(rotation) * d_cave; }
    // Gravity (CAVE -y) in camera coordinates: what "down" is in the image.
    vec3 down_in_camera() const { return direction_to_camera(vec3{0.0f, -1.0f, 0.0f}); }
};

// A camera at `position` looking at `target`, its image rows level (no roll). Throws
// std::invalid_argument when the two coincide or the camera looks straight up or down.
CameraPose camera_looking_at(vec3 position, vec3 target);

// The paper's mounting (sec. 5.1): on the frame at the open side, opposite the centre
// wall, 2.80 m up, looking down at the trainee -- 1.6 m behind the cube's centre so that a
// trainee at the centre is beyond the Kinect v1's 1.8 m minimum distance.
CameraPose paper_kinect_mount();

// {"position": [x, y, z], "look_at": [x, y, z]} or {"position": [...], "rotation":
// [[r00, r01, r02], [r10, ...], [...]]} (camera -> CAVE, rows; must be a rotation).
// Errors are ConfigErrors naming the file and field.
CameraPose load_camera_pose(const std::filesystem::path& path);
CameraPose parse_camera_pose(const ConfigNode& node);

}  // namespace cave
