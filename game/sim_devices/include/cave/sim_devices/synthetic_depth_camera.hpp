#pragma once
// The synthetic depth camera: the engine renders the CAVE (floor, three walls, the room
// behind its open side) and up to four posed people from the sensor's pose with the
// sensor's intrinsics, reads the depth buffer back, turns it into true z-depth and then
// into what a Kinect v1 would report (DepthSensorModel: Table-1-shaped error,
// quantisation, noise, dropouts). The true head centres are known, so the head tracker
// can be measured against them. A distorted lens (intrinsics with k1..k3, p1, p2) is
// simulated by rendering a larger pinhole picture and looking each sensor pixel up where
// the lens bent its ray from.
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "cave/depth/camera_pose.hpp"
#include "cave/depth/sensor_model.hpp"
#include "cave/ecs/world.hpp"
#include "cave/render/context.hpp"
#include "cave/render/draw_list.hpp"
#include "cave/render/offscreen.hpp"
#include "cave/render/renderer.hpp"
#include "cave/scene/assets.hpp"
#include "cave/sim_devices/synthetic_person.hpp"

namespace cave {

// A pinhole projection for pixel-centred intrinsics (OpenCV's: the top-left pixel's
// centre is (0, 0)), in the engine's convention (eye looking down -z, NDC y up, depth
// 0..1): a point the intrinsics put at pixel (u, v) lands on that pixel's centre.
mat4 projection_from_intrinsics(const DepthIntrinsics& k, std::uint32_t width, std::uint32_t height, float near_m, float far_m);
// The eye-space view matrix of a camera pose (x right, y down, z forward -> eye space).
mat4 view_from_camera_pose(const CameraPose& pose);

class SyntheticDepthCamera {
public:
    static constexpr std::size_t max_people = 4;

    SyntheticDepthCamera(GpuContext& gpu, CameraPose pose, DepthIntrinsics intrinsics, std::uint32_t width = 640, std::uint32_t height = 480,
                         DepthSensorModel model = {}, std::uint64_t seed = 1);
    ~SyntheticDepthCamera();
    SyntheticDepthCamera(const SyntheticDepthCamera&) = delete;
    SyntheticDepthCamera& operator=(const SyntheticDepthCamera&) = delete;

    // One frame of `people` (up to max_people), `dark` 0..1 as in DepthSensorModel:
    // the sensor's millimetres into `out_mm` (width * height).
    void capture(std::span<const PersonPose> people, float dark, std::span<std::uint16_t> out_mm);
    // The same with props (up to max_props boxes and ellipsoids: a calibration board).
    void capture(std::span<const PersonPose> people, std::span<const BodyPart> props, float dark, std::span<std::uint16_t> out_mm);
    static constexpr std::size_t max_props = 4;
    // The true z-depth of the last capture, metres (0 where nothing was drawn).
    std::span<const float> true_depth() const { return true_z_; }

    const CameraPose& pose() const { return pose_; }
    const DepthIntrinsics& intrinsics() const { return intrinsics_; }
    std::uint32_t width() const { return width_; }
    std::uint32_t height() const { return height_; }
    DepthSensorModel& model() { return model_; }
    // Renders the empty CAVE only (for the tracker's background model).
    void capture_empty(std::span<std::uint16_t> out_mm) { capture({}, 0.0f, out_mm); }

private:
    CameraPose pose_;
    DepthIntrinsics intrinsics_;
    std::uint32_t width_, height_;
    DepthSensorModel model_;
    Pcg32 rng_;
    World world_;
    AssetStore assets_;
    std::vector<Entity> parts_;  // max_people * body_part_count()
    MeshHandle box_, ball_;
    std::unique_ptr<Renderer> renderer_;
    std::unique_ptr<OffscreenTarget> target_;
    RenderView view_;
    DrawList draws_;  // rebuilt every frame into the same storage
    std::vector<float> true_z_;
    // With a distorted lens: the pinhole picture's z (its size and where each sensor pixel
    // reads from it, -1 for outside it); empty without one (the render is the sensor's).
    std::vector<float> pinhole_z_;
    std::vector<std::int32_t> lens_lookup_;
    float near_ = 0.3f, far_ = 12.0f;
};

}  // namespace cave
