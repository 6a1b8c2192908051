#include "cave/depth/head_tracking_device.hpp"

#include <stdexcept>

namespace cave {

DepthIntrinsics read_depth_intrinsics(const ConfigNode& node, const std::filesystem::path& folder) {
    if (node.is_string()) {
        // A lens file (what cave calibrate-intrinsics writes), relative to the config's folder.
        const std::filesystem::path file = folder / node.as_string();
        if (!std::filesystem::is_regular_file(file)) node.fail("no lens file " + file.string());
        return load_lens_model(file);
    }
    if (node.is_object()) return read_lens_model(node);
    const vec4 v = node.as_vec4();
    if (!(v.x > 0.0f) || !(v.y > 0.0f)) node.fail("fx and fy must be positive");
    DepthIntrinsics k;
    k.fx = v.x, k.fy = v.y, k.cx = v.z, k.cy = v.w;
    return k;
}

KinectHeadConfig load_kinect_head_config(const std::filesystem::path& path) {
    const JsonDocument doc = load_json_file(path);
    const ConfigNode root(doc);
    root.expect_object();
    root.expect_only({"description", "pose", "intrinsics", "background_frames", "correction", "default_head", "hold_s", "fade_s", "capture"});
    KinectHeadConfig c;
    if (auto pose = root.find("pose")) c.tracker.pose = parse_camera_pose(*pose);
    if (auto k = root.find("intrinsics")) c.intrinsics = read_depth_intrinsics(*k, path.parent_path());
    if (auto n = root.find("background_frames")) c.background_frames = n->as_uint32();
    if (auto t = root.find("correction")) c.correction = path.parent_path() / t->as_string();
    c.tracker.default_head = root.get_or("default_head", c.tracker.default_head);
    c.tracker.hold_s = root.get_or("hold_s", c.tracker.hold_s);
    c.tracker.fade_s = root.get_or("fade_s", c.tracker.fade_s);
    if (c.tracker.hold_s < 0 || c.tracker.fade_s < 0) root.fail("hold_s and fade_s must not be negative");
    if (auto cap = root.find("capture")) {
        cap->expect_object();
        cap->expect_only({"backend", "device", "format", "uri", "depth_100_um"});
        const std::string backend = cap->get_or<std::string>("backend", "v4l2");
        if (backend == "openni2") c.capture.backend = DepthCaptureConfig::Backend::openni2;
        else if (backend != "v4l2") (*cap)["backend"].fail_expected("v4l2 or openni2");
        c.capture.device = cap->get_or<std::string>("device", c.capture.device);
        if (auto f = cap->find("format")) {
            c.capture.format = parse_depth_pixel_format(f->as_string());
            if (!c.capture.format || *c.capture.format == DepthPixelFormat::u16mm) f->fail_expected("z16, y16 or y10b");
        }
        c.capture.uri = cap->get_or<std::string>("uri", "");
        c.capture.hundred_um = cap->get_or("depth_100_um", false);
    }
    return c;
}

std::unique_ptr<Device> make_live_depth_camera(const std::string& id, const KinectHeadConfig& config) {
    if (config.capture.backend == DepthCaptureConfig::Backend::openni2) {
        OpenNi2Options o;
        o.uri = config.capture.uri, o.hundred_um = config.capture.hundred_um;
        return make_openni2_depth_camera(id, o);
    }
    V4l2DepthOptions o;
    o.device = config.capture.device, o.format = config.capture.format;
    if (config.intrinsics) o.intrinsics = *config.intrinsics;
    return make_v4l2_depth_camera(id, o);
}

// Sees the camera's samples on their way to the hub: tracks each depth frame (before
// passing it on, while the frame is surely still the camera's), then emits the head.
class HeadTrackingDevice::TrackingSink final : public SampleSink {
public:
    TrackingSink(HeadTrackingDevice& device, SampleSink& out) : d_(device), out_(out) {}
    void emit(std::uint16_t local, Sample& s) override {
        const bool frame = track(local, s);
        out_.emit(local, s);
        if (frame) emit_head(s, false);
    }
    void emit_recorded(std::uint16_t local, Sample& s) override {
        const bool frame = track(local, s);
        out_.emit_recorded(local, s);
        if (frame) emit_head(s, true);
    }
    DepthFramePool& depth_pool() override { return out_.depth_pool(); }
    void count_dropped(std::uint64_t n) override { out_.count_dropped(n); }

private:
    bool track(std::uint16_t local, const Sample& s) {
        if (!d_.has_depth_ || local != d_.depth_stream_ || !s.data.depth.valid()) return false;
        const DepthFrame& f = out_.depth_pool().frame(s.data.depth);
        DepthImage image = DepthImage::of(f);
        if (d_.config_.intrinsics) image.intrinsics = *d_.config_.intrinsics;
        const double t = ns_to_seconds(s.host_time);
        ++d_.frames_;
        if (d_.frames_ <= d_.config_.background_frames) {
            d_.tracker_.learn_background(image);
            return false;
        }
        estimate_ = d_.tracker_.update(image, t);
        time_ = s.host_time, device_time_ = s.device_time;
        return estimate_.state != HeadTrackState::searching;
    }
    void emit_head(const Sample&, bool recorded) {
        Sample head;
        head.kind = SampleKind::pose;
        head.data.pose.position[0] = estimate_.position.x;
        head.data.pose.position[1] = estimate_.position.y;
        head.data.pose.position[2] = estimate_.position.z;
        head.data.pose.orientation[3] = 1.0f;  // position only: a depth camera does not see where the eyes look
        head.data.pose.confidence = estimate_.confidence;
        head.device_time = device_time_;
        if (recorded) {
            // A replayed camera: the pose keeps the frame's time, numbered by this device.
            head.host_time = time_;
            head.sequence = d_.sequence_++;
            out_.emit_recorded(d_.head_stream_, head);
        } else {
            out_.emit(d_.head_stream_, head);
        }
    }
    HeadTrackingDevice& d_;
    SampleSink& out_;
    HeadEstimate estimate_;
    Nanoseconds time_ = 0, device_time_ = -1;
};

HeadTrackingDevice::HeadTrackingDevice(std::unique_ptr<Device> camera, KinectHeadConfig config)
    : camera_(std::move(camera)), config_(std::move(config)), tracker_(config_.tracker) {
    if (config_.correction) {
        table_ = DepthCorrectionTable::load(*config_.correction);
        tracker_.set_correction(&table_);
    }
    const std::vector<StreamInfo> inner = camera_->streams();
    for (std::size_t i = 0; i < inner.size(); ++i)
        if (inner[i].kind == SampleKind::depth_frame && !has_depth_) depth_stream_ = static_cast<std::uint16_t>(i), has_depth_ = true;
    head_stream_ = static_cast<std::uint16_t>(inner.size());
}

std::vector<StreamInfo> HeadTrackingDevice::streams() const {
    std::vector<StreamInfo> s = camera_->streams();
    StreamInfo head{"head", SampleKind::pose, 30.0, "m"};
    s.push_back(head);
    return s;
}

ReadResult HeadTrackingDevice::read(SampleSink& sink, Nanoseconds now, Nanoseconds timeout) {
    TrackingSink tracking(*this, sink);
    return camera_->read(tracking, now, timeout);
}

}  // namespace cave
