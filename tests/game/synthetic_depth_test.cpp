// The synthetic depth camera renders what the geometry says: a board's depth at its corner
// pixels, the head's distance, through the engine's renderer on lavapipe.
#include <gtest/gtest.h>

#include <cmath>

#include "cave/depth/calibration_sweep.hpp"
#include "depth_calibration.hpp"
#include "synthetic_depth_camera.hpp"

namespace cave {
namespace {

const DepthIntrinsics kinect{525.0f, 525.0f, 319.5f, 239.5f};

DepthSensorModel perfect_sensor() {
    DepthSensorModel m;
    m.systematic_scale = 0.0f, m.noise_scale = 0.0f, m.quantise = false, m.dropout = 0.0f, m.edge_dropout = 0.0f;
    return m;
}

TEST(SyntheticDepth, ProjectionPutsPointsOnTheIntrinsicsPixel) {
    const mat4 p = projection_from_intrinsics({500.0f, 480.0f, 300.0f, 200.0f}, 640, 480, 0.3f, 12.0f);
    // A camera-frame point (x right, y down, z forward) is eye (x, -y, -z).
    const vec3 cam{0.4f, -0.3f, 2.0f};
    const vec4 clip = p * vec4(cam.x, -cam.y, -cam.z, 1.0f);
    const float ndc_x = clip.x / clip.w, ndc_y_up = clip.y / clip.w;
    const float u = (ndc_x + 1.0f) * 0.5f * 640.0f - 0.5f, v = (1.0f - ndc_y_up) * 0.5f * 480.0f - 0.5f;
    EXPECT_NEAR(u, 500.0f * 0.4f / 2.0f + 300.0f, 1e-3f);
    EXPECT_NEAR(v, 480.0f * -0.3f / 2.0f + 200.0f, 1e-3f);
}

TEST(SyntheticDepth, TheRenderedBoardIsWhereTheTrackerSaysItIs) {
    GpuContext gpu;
    const CameraPose camera = paper_kinect_mount();
    SyntheticDepthCamera depth(gpu, camera, kinect, 640, 480, perfect_sensor(), 1);
    const Checkerboard board{9, 7, 0.08f};
    const TrackerToCamera extrinsics = tracker_to_camera(camera);
    double sum = 0;
    std::size_t n = 0;
    float worst = 0;
    DepthFrame frame;
    frame.width = 640, frame.height = 480, frame.intrinsics = kinect;
    frame.depth_mm.resize(640 * 480);
    for (const TrackedBoardPose& pose : sweep_board_poses(20, 5, board, camera, kinect, 640, 480, SweepVolume{1.0f, 3.2f, 0.6f, 0.35f, cave_interior()})) {
        const BodyPart prop = board_prop(board, pose);
        depth.capture({}, std::span<const BodyPart>(&prop, 1), 0.0f, frame.depth_mm);
        const std::vector<vec3> corners = corners_in_camera(checkerboard_corners(board, pose), extrinsics);
        for (const DepthObservation& o : observe_corners(corners, frame)) {
            // The board's z along the corner pixel's ray against the corner's own z.
            const float true_mm = 1000.0f * distance_to_z(o.pixel, o.true_distance_m, kinect);
            const float err = std::abs(o.measured_mm - true_mm);
            sum += double{err};
            worst = std::max(worst, err);
            ++n;
        }
    }
    ASSERT_GT(n, 500u);
    EXPECT_LT(sum / static_cast<double>(n), 2.0) << "mean |rendered - true| mm";
    EXPECT_LT(worst, 10.0f);
}

}  // namespace
}  // namespace cave
