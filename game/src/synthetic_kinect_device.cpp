#include "synthetic_kinect_device.hpp"

#include "cave/depth/camera_pose.hpp"
#include "cave/render/context.hpp"
#include "depth_sequences.hpp"
#include "synthetic_depth_camera.hpp"

namespace cave {

namespace {

class SyntheticKinect final : public Device {
public:
    SyntheticKinect(std::string id, std::uint64_t seed) : id_(std::move(id)), seed_(seed) {}
    std::string id() const override { return id_; }
    std::vector<StreamInfo> streams() const override { return {{"depth", SampleKind::depth_frame, 30.0, "mm"}}; }
    bool threaded() const override { return false; }

    bool connect(std::string& error) override {
        try {
            if (!camera_) {
                gpu_ = std::make_unique<GpuContext>();
                camera_ = std::make_unique<SyntheticDepthCamera>(*gpu_, paper_kinect_mount(), intrinsics_, 640, 480, DepthSensorModel{}, seed_);
            }
        } catch (const std::exception& e) {
            error = std::string("the synthetic Kinect needs a Vulkan device to render with: ") + e.what();
            return false;
        }
        next_ = -1;
        return true;
    }
    void disconnect() override {}

    ReadResult read(SampleSink& sink, Nanoseconds now, Nanoseconds) override {
        if (next_ < 0) next_ = now, start_ = now;
        while (next_ <= now) {
            produce(sink, next_, next_ - start_);
            next_ += period_;
        }
        return {};
    }

private:
    void produce(SampleSink& sink, Nanoseconds t, Nanoseconds since) {
        DepthFramePool& pool = sink.depth_pool();
        const DepthFrameHandle h = pool.acquire();
        if (!h.valid()) {
            sink.count_dropped(1);
            ++sequence_;
            return;
        }
        DepthFrame& f = pool.frame(h);
        f.intrinsics = intrinsics_;
        if (f.width == 640 && f.height == 480) {
            const DepthSequenceFrame scene = depth_session_at(ns_to_seconds(since));
            camera_->capture(scene.people, scene.dark, f.depth_mm);
        } else {
            std::fill(f.depth_mm.begin(), f.depth_mm.end(), std::uint16_t{0});  // a pool of another size: no picture
        }
        Sample s;
        s.host_time = t;
        s.device_time = since + 1'000'000'000;
        s.sequence = sequence_++;
        s.data.depth = h;
        sink.emit_recorded(0, s);
    }

    std::string id_;
    std::uint64_t seed_;
    DepthIntrinsics intrinsics_{525.0f, 525.0f, 319.5f, 239.5f};
    std::unique_ptr<GpuContext> gpu_;
    std::unique_ptr<SyntheticDepthCamera> camera_;
    Nanoseconds period_ = 1'000'000'000 / 30, next_ = -1, start_ = 0;
    std::uint32_t sequence_ = 0;
};

}  // namespace

std::unique_ptr<Device> make_synthetic_kinect(const std::string& id, std::uint64_t seed) { return std::make_unique<SyntheticKinect>(id, seed); }

}  // namespace cave
