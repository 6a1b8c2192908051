#pragma once
// The tracked checkerboard of Avetisyan et al. (sec. 3.1): a 6-DOF tracker reports the
// board's centre O and rotation R; with w x h inner corners of square size alpha the corner
// positions follow (eqs. 1-5), move into the camera frame through the tracker-to-camera
// extrinsics (eq. 6), and give the true distance of every corner (eq. 7) -- which, paired
// with what the depth camera measured at the corner's pixel, fills the lookup table (eq. 8).
#include <cstdint>
#include <vector>

#include "cave/core/math.hpp"
#include "cave/hal/depth_frame_pool.hpp"

namespace cave {

struct Checkerboard {
    std::uint32_t w = 8, h = 6;  // inner corners (Table 1's board: 8 x 6)
    float alpha_m = 0.06f;  // edge of one square
};

struct TrackedBoardPose {
    vec3 centre;  // O, tracker frame, m
    mat3 rotation;  // R as the paper uses it: R O is the centre with the board turned square to the tracker's z axis
};

// Tracker frame -> camera frame (eq. 6): X_K = R_K X + T_K.
struct TrackerToCamera {
    mat3 rotation{1.0f};
    vec3 translation{0.0f};
};

// Eqs. 1-5: the corners in the tracker frame, i = 0 .. w*h-1 from the top-left, row by row.
std::vector<vec3> checkerboard_corners(const Checkerboard& board, const TrackedBoardPose& pose);
// Eqs. 6-7: the corners in the camera frame, and their distances from the camera.
std::vector<vec3> corners_in_camera(const std::vector<vec3>& corners, const TrackerToCamera& extrinsics);
float corner_distance(vec3 corner_in_camera);  // eq. 7

// The z-depth of the point `distance_m` from the camera along pixel (u, v)'s ray: what a
// depth camera reports for it (eq. 7's distances are along rays, frames carry z).
float distance_to_z(vec2 pixel, float distance_m, const DepthIntrinsics& k);

// The depth image's pixel for an IR image's pixel on a Kinect v1 (eqs. 9-10, after
// Macknojia et al.): the IR and depth images are offset by (5, 4) pixels.
vec2 ir_to_depth_pixel(vec2 ir_pixel);

// One pair for eq. 8: at this depth pixel the camera measured `measured_mm`; the tracker
// says the true distance is `true_distance_m` (eq. 7).
struct DepthObservation {
    vec2 pixel;
    float measured_mm;
    float true_distance_m;
};

// A board pose's observations: each corner projected with the intrinsics (the camera's
// view of it -- the paper finds it in the IR image and maps it with eqs. 9-10), the depth
// read at that pixel; corners outside the image or without a reading are skipped.
std::vector<DepthObservation> observe_corners(const std::vector<vec3>& corners_camera, const DepthFrame& frame);

}  // namespace cave
