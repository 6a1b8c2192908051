#include <OpenNI.h>

#include <cmath>
#include <mutex>

#include "cave/depth/capture.hpp"

namespace cave {

namespace {

// OpenNI2 is one library-wide state: initialised once per process, for every camera.
bool openni_ready(std::string& error) {
    static std::once_flag once;
    static bool ok = false;
    static std::string why;
    std::call_once(once, [] {
        ok = openni::OpenNI::initialize() == openni::STATUS_OK;
        if (!ok) why = openni::OpenNI::getExtendedError();
    });
    if (!ok) error = "OpenNI2 cannot start: " + why;
    return ok;
}

class OpenNi2DepthCamera final : public Device {
public:
    OpenNi2DepthCamera(std::string id, OpenNi2Options o) : id_(std::move(id)), o_(std::move(o)) {}
    ~OpenNi2DepthCamera() override { disconnect(); }
    std::string id() const override { return id_; }
    std::vector<StreamInfo> streams() const override { return {{"depth", SampleKind::depth_frame, static_cast<double>(o_.fps), "mm"}}; }

    bool connect(std::string& error) override {
        disconnect();
        if (!openni_ready(error)) return false;
        const char* uri = o_.uri.empty() ? openni::ANY_DEVICE : o_.uri.c_str();
        if (device_.open(uri) != openni::STATUS_OK) {
            error = (o_.uri.empty() ? std::string("no OpenNI2 depth camera found") : "OpenNI2 cannot open " + o_.uri) + ": " +
                    openni::OpenNI::getExtendedError();
            return false;
        }
        if (depth_.create(device_, openni::SENSOR_DEPTH) != openni::STATUS_OK) {
            error = "OpenNI2: " + o_.uri + " has no depth sensor: " + openni::OpenNI::getExtendedError();
            return fail();
        }
        const bool file = device_.isFile();
        if (!file) {
            openni::VideoMode mode;
            mode.setResolution(static_cast<int>(o_.width), static_cast<int>(o_.height));
            mode.setFps(static_cast<int>(o_.fps));
            mode.setPixelFormat(o_.hundred_um ? openni::PIXEL_FORMAT_DEPTH_100_UM : openni::PIXEL_FORMAT_DEPTH_1_MM);
            if (depth_.setVideoMode(mode) != openni::STATUS_OK) {
                error = "OpenNI2: the camera refuses " + std::to_string(o_.width) + "x" + std::to_string(o_.height) + " at " +
                        std::to_string(o_.fps) + " Hz in " + (o_.hundred_um ? "DEPTH_100_UM" : "DEPTH_1_MM");
                return fail();
            }
        }
        if (depth_.start() != openni::STATUS_OK) {
            error = std::string("OpenNI2: the depth stream does not start: ") + openni::OpenNI::getExtendedError();
            return fail();
        }
        // Intrinsics from the field of view (OpenNI2 reports no principal point: the centre).
        const openni::VideoMode mode = depth_.getVideoMode();
        width_ = static_cast<std::uint32_t>(mode.getResolutionX()), height_ = static_cast<std::uint32_t>(mode.getResolutionY());
        units_mm_ = mode.getPixelFormat() == openni::PIXEL_FORMAT_DEPTH_100_UM ? 0.1 : 1.0;
        const float hfov = depth_.getHorizontalFieldOfView(), vfov = depth_.getVerticalFieldOfView();
        intrinsics_ = {static_cast<float>(width_) / (2.0f * std::tan(hfov / 2.0f)), static_cast<float>(height_) / (2.0f * std::tan(vfov / 2.0f)),
                       (static_cast<float>(width_) - 1.0f) / 2.0f, (static_cast<float>(height_) - 1.0f) / 2.0f};
        sequence_ = FrameSequence{};
        return true;
    }

    ReadResult read(SampleSink& sink, Nanoseconds, Nanoseconds timeout) override {
        openni::VideoStream* streams[] = {&depth_};
        int ready = -1;
        const openni::Status waited = openni::OpenNI::waitForAnyStream(streams, 1, &ready, static_cast<int>(timeout / 1'000'000));
        if (waited == openni::STATUS_TIME_OUT) return {};
        if (waited != openni::STATUS_OK) return {ReadStatus::lost, std::string("OpenNI2: ") + openni::OpenNI::getExtendedError()};
        openni::VideoFrameRef frame;
        if (depth_.readFrame(&frame) != openni::STATUS_OK || !frame.isValid()) return {ReadStatus::lost, "OpenNI2: the depth stream stopped"};
        sink.count_dropped(sequence_.observe(static_cast<std::uint32_t>(frame.getFrameIndex())));
        DepthFramePool& pool = sink.depth_pool();
        const DepthFrameHandle h = pool.acquire();
        if (!h.valid()) {
            sink.count_dropped(1);
            return {};
        }
        DepthFrame& f = pool.frame(h);
        const auto w = static_cast<std::uint32_t>(frame.getWidth()), hgt = static_cast<std::uint32_t>(frame.getHeight());
        const auto* bytes = static_cast<const std::uint8_t*>(frame.getData());
        DepthDecodeOptions d;
        d.units_mm = units_mm_, d.stride_bytes = static_cast<std::size_t>(frame.getStrideInBytes());
        if (f.width != w || f.height != hgt ||
            !decode_depth(DepthPixelFormat::z16, std::span<const std::uint8_t>(bytes, static_cast<std::size_t>(frame.getDataSize())), w, hgt,
                          f.depth_mm, d)
                 .ok) {
            pool.release(h);
            sink.count_dropped(1);
            return {};
        }
        f.intrinsics = intrinsics_;
        Sample s;
        s.device_time = static_cast<Nanoseconds>(frame.getTimestamp()) * 1000;  // microseconds
        s.data.depth = h;
        sink.emit(0, s);
        return {};
    }

    void disconnect() override {
        if (depth_.isValid()) {
            depth_.stop();
            depth_.destroy();
        }
        if (device_.isValid()) device_.close();
    }

private:
    bool fail() {
        disconnect();
        return false;
    }
    std::string id_;
    OpenNi2Options o_;
    openni::Device device_;
    openni::VideoStream depth_;
    std::uint32_t width_ = 0, height_ = 0;
    double units_mm_ = 1.0;
    DepthIntrinsics intrinsics_;
    FrameSequence sequence_;
};

}  // namespace

std::unique_ptr<Device> make_openni2_depth_camera(std::string id, OpenNi2Options options) {
    return std::make_unique<OpenNi2DepthCamera>(std::move(id), std::move(options));
}

}  // namespace cave
