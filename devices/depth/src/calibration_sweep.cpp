#include "cave/depth/calibration_sweep.hpp"

#include "cave/depth/correction_table.hpp"

#include <algorithm>
#include <cmath>

namespace cave {

Aabb cave_interior() {
    Aabb box;
    box.add({-1.2f, 0.1f, -1.2f});
    box.add({1.2f, 2.45f, 1.2f});
    return box;
}

TrackerToCamera tracker_to_camera(const CameraPose& pose) {
    const mat3 r = glm::transpose(pose.rotation);
    return {r, -(r * pose.position)};
}

namespace {

bool all_in_image(const std::vector<vec3>& corners_camera, const DepthIntrinsics& k, std::uint32_t w, std::uint32_t h) {
    for (const vec3& c : corners_camera) {
        if (c.z <= 0.1f) return false;
        const vec2 p = k.project(c);
        if (p.x < 2.0f || p.y < 2.0f || p.x > static_cast<float>(w) - 3.0f || p.y > static_cast<float>(h) - 3.0f) return false;
    }
    return true;
}

// The depth of the board plane along pixel (u, v)'s ray, camera frame.
float plane_z(vec3 point, vec3 normal, const DepthIntrinsics& k, float u, float v) {
    const vec3 ray = k.ray({u, v});
    const float denom = glm::dot(normal, ray);
    if (std::abs(denom) < 1e-6f) return 0.0f;
    return glm::dot(normal, point) / denom;  // z, since ray.z = 1
}

}  // namespace

std::vector<TrackedBoardPose> sweep_board_poses(std::uint32_t count, std::uint64_t seed, const Checkerboard& board, const CameraPose& camera,
                                                const DepthIntrinsics& k, std::uint32_t width, std::uint32_t height, const SweepVolume& volume) {
    Pcg32 rng = Pcg32::from_seed(seed);
    const TrackerToCamera extrinsics = tracker_to_camera(camera);
    std::vector<TrackedBoardPose> poses;
    for (std::uint32_t attempts = 0; poses.size() < count && attempts < count * 50; ++attempts) {
        // A board facing the camera (its normal along -z of the camera), turned a little.
        const float z = static_cast<float>(rng.uniform(volume.near_m, volume.far_m));
        const float u = static_cast<float>(rng.uniform(0.0, width)), v = static_cast<float>(rng.uniform(0.0, height));
        const vec3 centre_camera = k.unproject({u, v}, z);
        const float yaw = static_cast<float>(rng.uniform(-volume.max_tilt_rad, volume.max_tilt_rad));
        const float pitch = static_cast<float>(rng.uniform(-volume.max_tilt_rad, volume.max_tilt_rad));
        const float roll = static_cast<float>(rng.uniform(-volume.max_roll_rad, volume.max_roll_rad));
        // Board axes in the camera frame: x right, y up (the camera's -y), normal towards the camera.
        const mat3 facing(vec3{1, 0, 0}, vec3{0, -1, 0}, vec3{0, 0, -1});
        const mat3 turn =
            mat3(glm::mat4_cast(glm::angleAxis(yaw, vec3{0, 1, 0}) * glm::angleAxis(pitch, vec3{1, 0, 0}) * glm::angleAxis(roll, vec3{0, 0, 1})));
        const mat3 board_in_camera = turn * facing;
        // Into the tracker's frame: X = R_K^-1 (X_K - T_K).
        const mat3 camera_to_tracker = glm::transpose(extrinsics.rotation);
        TrackedBoardPose pose;
        pose.centre = camera_to_tracker * (centre_camera - extrinsics.translation);
        pose.rotation = glm::transpose(camera_to_tracker * board_in_camera);  // R: the board turned square (eq. 1)
        const std::vector<vec3> corners = checkerboard_corners(board, pose);
        if (!all_in_image(corners_in_camera(corners, extrinsics), k, width, height)) continue;
        if (!volume.room.empty() && !std::all_of(corners.begin(), corners.end(), [&](vec3 c) {
                return glm::all(glm::greaterThanEqual(c, volume.room.min)) && glm::all(glm::lessThanEqual(c, volume.room.max));
            }))
            continue;
        poses.push_back(pose);
    }
    return poses;
}

std::vector<DepthObservation> simulate_corner_observations(const Checkerboard& board, const TrackedBoardPose& pose, const TrackerToCamera& extrinsics,
                                                           const DepthIntrinsics& k, std::uint32_t width, std::uint32_t height,
                                                           const DepthSensorModel& model, Pcg32& rng) {
    const std::vector<vec3> corners = corners_in_camera(checkerboard_corners(board, pose), extrinsics);
    if (corners.size() < 2) return {};
    // The board's plane through three corners.
    const vec3 a = corners.front(), b = corners[board.w - 1], c = corners.back();
    const vec3 normal = glm::normalize(glm::cross(b - a, c - a));
    std::vector<DepthObservation> out;
    for (const vec3& corner : corners) {
        const vec2 p = k.project(corner);
        const float u = std::round(p.x), v = std::round(p.y);
        if (u < 0.0f || v < 0.0f || u >= static_cast<float>(width) || v >= static_cast<float>(height)) continue;
        // The camera reads the board where the pixel's ray meets it, not at the corner itself.
        const std::uint16_t mm = sensor_reading_mm(u, v, plane_z(a, normal, k, u, v), k, model, rng);
        if (!mm) continue;
        out.push_back({vec2{u, v}, static_cast<float>(mm), corner_distance(corner)});
    }
    return out;
}

HeldOutError held_out_error(const DepthCorrectionTable& table, const Checkerboard& board, const CameraPose& camera, const DepthIntrinsics& k,
                            const SweepVolume& volume, const DepthSensorModel& model, std::uint64_t seed, std::uint32_t poses) {
    const TrackerToCamera extrinsics = tracker_to_camera(camera);
    const std::uint32_t w = table.layout().width, h = table.layout().height;
    Pcg32 rng = Pcg32::from_seed(seed);
    std::vector<DepthObservation> observations;
    for (const TrackedBoardPose& pose : sweep_board_poses(poses, seed, board, camera, k, w, h, volume)) {
        const auto seen = simulate_corner_observations(board, pose, extrinsics, k, w, h, model, rng);
        observations.insert(observations.end(), seen.begin(), seen.end());
    }
    return held_out_error(table, observations, k);
}

HeldOutError held_out_error(const DepthCorrectionTable& table, std::span<const DepthObservation> observations, const DepthIntrinsics& k) {
    HeldOutError e;
    for (const DepthObservation& o : observations) {
        const double true_mm = 1000.0 * double{distance_to_z(o.pixel, o.true_distance_m, k)};
        e.raw_mae_mm += std::abs(double{o.measured_mm} - true_mm);
        e.corrected_mae_mm += std::abs(double{o.measured_mm + table.correction_mm(o.pixel.x, o.pixel.y, o.measured_mm)} - true_mm);
        ++e.corners;
    }
    if (e.corners) e.raw_mae_mm /= static_cast<double>(e.corners), e.corrected_mae_mm /= static_cast<double>(e.corners);
    return e;
}

}  // namespace cave
