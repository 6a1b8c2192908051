#pragma once
// The calibration procedure's board sweep, simulated: tracked checkerboard poses spread
// over the camera's working volume (as a person sweeping the board would, the paper's
// "cover the whole volume"), each observed by a modelled sensor at its corners. The
// tracker's frame is the CAVE's; the camera sits at its pose in it.
#include <cstdint>
#include <span>
#include <vector>

#include "cave/depth/camera_pose.hpp"
#include "cave/depth/checkerboard.hpp"
#include "cave/depth/sensor_model.hpp"

namespace cave {

struct SweepVolume {
    float near_m = 0.8f, far_m = 3.6f;  // board distances from the camera
    float max_tilt_rad = 0.6f;  // yaw and pitch of the board towards the camera, each way
    float max_roll_rad = 0.35f;
    // Where the board can be, tracker frame (a board inside the CAVE cannot be behind its
    // walls); empty: anywhere.
    Aabb room;
};
// The Kassel CAVE's inside, a little in from its walls, floor and top.
Aabb cave_interior();

// The tracker-to-camera extrinsics (eq. 6) of a camera at `pose` in a tracker whose frame is the CAVE's.
TrackerToCamera tracker_to_camera(const CameraPose& pose);

// `count` board poses whose inner corners all project into the image (width x height).
std::vector<TrackedBoardPose> sweep_board_poses(std::uint32_t count, std::uint64_t seed, const Checkerboard& board, const CameraPose& camera,
                                                const DepthIntrinsics& k, std::uint32_t width, std::uint32_t height, const SweepVolume& volume = {});

// The board's corners as a modelled sensor reads them: each corner's pixel, its reading at
// the true depth of the board there, and the tracker's true distance (eqs. 1-7).
std::vector<DepthObservation> simulate_corner_observations(const Checkerboard& board, const TrackedBoardPose& pose, const TrackerToCamera& extrinsics,
                                                           const DepthIntrinsics& k, std::uint32_t width, std::uint32_t height,
                                                           const DepthSensorModel& model, Pcg32& rng);

// How well a table corrects boards it never saw: `poses` boards of another seed, read by
// `model` at their corners; the mean |measured - true| z before and after the table.
struct HeldOutError {
    double raw_mae_mm = 0, corrected_mae_mm = 0;
    std::size_t corners = 0;
};
class DepthCorrectionTable;
HeldOutError held_out_error(const DepthCorrectionTable& table, const Checkerboard& board, const CameraPose& camera, const DepthIntrinsics& k,
                            const SweepVolume& volume, const DepthSensorModel& model, std::uint64_t seed, std::uint32_t poses = 200);
// The same over given observations (a recorded sweep's held-out poses: measured against the
// tracker's true z through intrinsics `k`).
HeldOutError held_out_error(const DepthCorrectionTable& table, std::span<const DepthObservation> observations, const DepthIntrinsics& k);

}  // namespace cave
