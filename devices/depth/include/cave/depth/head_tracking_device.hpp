#pragma once
// A depth camera with the head tracker on it: wraps any depth device (a V4L2 or OpenNI2
// camera, the synthetic one, a replayed recording of one) and adds a "head" pose stream
// derived from its frames -- channel "<camera id>.head" -- so the display rig follows the
// trainee's head whether the frames come live or from a recording (the same frames give
// the same poses). The camera's own streams pass through unchanged.
//
// The first `background_frames` frames are the empty CAVE (the trainee steps in after the
// session starts); with none, frames count as background-free. Poses are emitted once the
// tracker has found a head, with the tracker's own hold-then-fade: bind the channel with
// min_confidence 0 (the estimate to use is always the one emitted; its confidence says how
// sure it is).
#include <filesystem>
#include <memory>
#include <optional>

#include "cave/depth/capture.hpp"
#include "cave/depth/correction_table.hpp"
#include "cave/depth/head_tracker.hpp"
#include "cave/hal/device.hpp"

namespace cave {

// How to reach the live camera: V4L2 (the Kinect v1 through gspca_kinect) or OpenNI2.
struct DepthCaptureConfig {
    enum class Backend { v4l2, openni2 } backend = Backend::v4l2;
    std::string device = "/dev/video0";  // v4l2
    std::optional<DepthPixelFormat> format;  // v4l2; none: the best offered
    std::string uri;  // openni2: a device URI or an .oni file; empty: the first camera
    bool hundred_um = false;  // openni2
};

struct KinectHeadConfig {
    HeadTrackerParams tracker;  // pose: the paper's mount by default
    std::optional<DepthIntrinsics> intrinsics;  // overrides the frames' own; none: the frames'
    std::uint32_t background_frames = 15;
    std::optional<std::filesystem::path> correction;  // a cave calibrate-depth table
    DepthCaptureConfig capture;
};

// The live camera the config describes (not yet connected).
std::unique_ptr<Device> make_live_depth_camera(const std::string& id, const KinectHeadConfig& config);

// A camera's intrinsics in a config: [fx, fy, cx, cy] (a pinhole), a lens object
// {"fx", "fy", "cx", "cy", "distortion": [k1, k2, p1, p2, k3]}, or the name of a lens file
// (what cave calibrate-intrinsics writes) relative to `folder`. ConfigErrors name the field.
DepthIntrinsics read_depth_intrinsics(const ConfigNode& node, const std::filesystem::path& folder);

// content/devices/kinect.json: {"pose": {"position": [...], "look_at": [...]},
// "intrinsics": (as read_depth_intrinsics reads them), "background_frames": 15, "correction": "file" (relative
// to the config's folder), "default_head": [x, y, z], "hold_s": 0.5, "fade_s": 1.5,
// "capture": {"backend": "v4l2", "device": "/dev/video0", "format": "y10b"} or
// {"backend": "openni2", "uri": "", "depth_100_um": false}}.
// Every field optional; ConfigErrors name the file and field.
KinectHeadConfig load_kinect_head_config(const std::filesystem::path& path);

class HeadTrackingDevice final : public Device {
public:
    // Throws std::runtime_error when the correction table cannot be loaded.
    HeadTrackingDevice(std::unique_ptr<Device> camera, KinectHeadConfig config);

    std::string id() const override { return camera_->id(); }
    std::vector<StreamInfo> streams() const override;
    bool connect(std::string& error) override { return camera_->connect(error); }
    ReadResult read(SampleSink& sink, Nanoseconds now, Nanoseconds timeout) override;
    void disconnect() override { camera_->disconnect(); }
    bool threaded() const override { return camera_->threaded(); }

    const HeadTracker& tracker() const { return tracker_; }
    std::uint64_t frames_tracked() const { return frames_; }

private:
    class TrackingSink;
    std::unique_ptr<Device> camera_;
    KinectHeadConfig config_;
    DepthCorrectionTable table_;
    HeadTracker tracker_;
    std::uint16_t depth_stream_ = 0, head_stream_ = 0;
    bool has_depth_ = false;
    std::uint32_t sequence_ = 0;
    std::uint64_t frames_ = 0;
};

}  // namespace cave
