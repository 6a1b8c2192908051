#include <fcntl.h>
#include <libv4l2.h>
#include <linux/videodev2.h>
#include <poll.h>
#include <sys/mman.h>

#include <cerrno>
#include <cstring>

#include "cave/depth/capture.hpp"

namespace cave {

std::uint32_t v4l2_fourcc_of(DepthPixelFormat f) {
    switch (f) {
        case DepthPixelFormat::z16: return V4L2_PIX_FMT_Z16;
        case DepthPixelFormat::y16: return V4L2_PIX_FMT_Y16;
        case DepthPixelFormat::y10b: return V4L2_PIX_FMT_Y10BPACK;
        case DepthPixelFormat::u16mm: return V4L2_PIX_FMT_Z16;
    }
    return 0;
}

std::optional<DepthPixelFormat> choose_v4l2_depth_format(std::span<const std::uint32_t> offered) {
    for (DepthPixelFormat f : {DepthPixelFormat::z16, DepthPixelFormat::y16, DepthPixelFormat::y10b})
        for (std::uint32_t o : offered)
            if (o == v4l2_fourcc_of(f)) return f;
    return std::nullopt;
}

std::string fourcc_name(std::uint32_t f) {
    std::string s;
    for (int i = 0; i < 4; ++i) {
        const char c = static_cast<char>((f >> (8 * i)) & 0xFF);
        s += c >= 32 && c < 127 ? c : '?';
    }
    return s;
}

std::uint64_t FrameSequence::observe(std::uint32_t sequence) {
    std::uint64_t gap = 0;
    if (started_ && sequence > last_ + 1) gap = sequence - last_ - 1;
    started_ = true;
    last_ = sequence;
    lost_ += gap;
    return gap;
}

namespace {

std::string errno_text() { return std::strerror(errno); }

class V4l2DepthCamera final : public Device {
public:
    V4l2DepthCamera(std::string id, V4l2DepthOptions o) : id_(std::move(id)), o_(std::move(o)) {}
    ~V4l2DepthCamera() override { disconnect(); }
    std::string id() const override { return id_; }
    std::vector<StreamInfo> streams() const override { return {{"depth", SampleKind::depth_frame, 30.0, "mm"}}; }

    bool connect(std::string& error) override {
        disconnect();
        fd_ = v4l2_open(o_.device.c_str(), O_RDWR | O_NONBLOCK);
        if (fd_ < 0) {
            error = o_.device + ": cannot open (" + errno_text() + ")" + (errno == EACCES ? ": add the user to the video group" : "");
            return false;
        }
        v4l2_capability cap{};
        if (v4l2_ioctl(fd_, VIDIOC_QUERYCAP, &cap) < 0 || !(cap.capabilities & V4L2_CAP_VIDEO_CAPTURE) || !(cap.capabilities & V4L2_CAP_STREAMING)) {
            error = o_.device + ": not a streaming video capture device";
            return fail();
        }
        std::vector<std::uint32_t> offered;
        for (v4l2_fmtdesc d{.index = 0, .type = V4L2_BUF_TYPE_VIDEO_CAPTURE}; v4l2_ioctl(fd_, VIDIOC_ENUM_FMT, &d) == 0; ++d.index)
            offered.push_back(d.pixelformat);
        const auto chosen = o_.format ? o_.format : choose_v4l2_depth_format(offered);
        if (!chosen) {
            std::string names;
            for (std::uint32_t f : offered) names += (names.empty() ? "" : ", ") + fourcc_name(f);
            error = o_.device + ": offers no depth format this build decodes (Z16, Y16, Y10B); it offers " + (names.empty() ? "none" : names) +
                    (names.find("GRBG") != std::string::npos ? " -- for a Kinect load gspca_kinect with depth_mode=1" : "");
            return fail();
        }
        v4l2_format fmt{};
        fmt.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
        fmt.fmt.pix.width = o_.width, fmt.fmt.pix.height = o_.height;
        fmt.fmt.pix.pixelformat = v4l2_fourcc_of(*chosen);
        fmt.fmt.pix.field = V4L2_FIELD_NONE;
        if (v4l2_ioctl(fd_, VIDIOC_S_FMT, &fmt) < 0 || fmt.fmt.pix.pixelformat != v4l2_fourcc_of(*chosen)) {
            error =
                o_.device + ": refuses " + fourcc_name(v4l2_fourcc_of(*chosen)) + " at " + std::to_string(o_.width) + "x" + std::to_string(o_.height);
            return fail();
        }
        format_ = *chosen;
        width_ = fmt.fmt.pix.width, height_ = fmt.fmt.pix.height, stride_ = fmt.fmt.pix.bytesperline;
        v4l2_requestbuffers req{};
        req.count = o_.buffers, req.type = V4L2_BUF_TYPE_VIDEO_CAPTURE, req.memory = V4L2_MEMORY_MMAP;
        if (v4l2_ioctl(fd_, VIDIOC_REQBUFS, &req) < 0 || req.count < 2) {
            error = o_.device + ": no mmap buffers (" + errno_text() + ")";
            return fail();
        }
        for (std::uint32_t i = 0; i < req.count; ++i) {
            v4l2_buffer b{};
            b.type = V4L2_BUF_TYPE_VIDEO_CAPTURE, b.memory = V4L2_MEMORY_MMAP, b.index = i;
            if (v4l2_ioctl(fd_, VIDIOC_QUERYBUF, &b) < 0) {
                error = o_.device + ": VIDIOC_QUERYBUF: " + errno_text();
                return fail();
            }
            void* p = v4l2_mmap(nullptr, b.length, PROT_READ | PROT_WRITE, MAP_SHARED, fd_, b.m.offset);
            if (p == MAP_FAILED) {
                error = o_.device + ": mmap: " + errno_text();
                return fail();
            }
            maps_.push_back({p, b.length});
            if (v4l2_ioctl(fd_, VIDIOC_QBUF, &b) < 0) {
                error = o_.device + ": VIDIOC_QBUF: " + errno_text();
                return fail();
            }
        }
        v4l2_buf_type type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
        if (v4l2_ioctl(fd_, VIDIOC_STREAMON, &type) < 0) {
            error = o_.device + ": VIDIOC_STREAMON: " + errno_text();
            return fail();
        }
        sequence_ = FrameSequence{};
        return true;
    }

    ReadResult read(SampleSink& sink, Nanoseconds, Nanoseconds timeout) override {
        pollfd p{fd_, POLLIN, 0};
        const int ready = poll(&p, 1, static_cast<int>(timeout / 1'000'000));
        if (ready < 0 && errno != EINTR) return {ReadStatus::lost, o_.device + ": poll: " + errno_text()};
        if (ready <= 0) return {};
        v4l2_buffer b{};
        b.type = V4L2_BUF_TYPE_VIDEO_CAPTURE, b.memory = V4L2_MEMORY_MMAP;
        if (v4l2_ioctl(fd_, VIDIOC_DQBUF, &b) < 0) {
            if (errno == EAGAIN) return {};
            return {ReadStatus::lost, o_.device + ": the camera went away (" + errno_text() + ")"};
        }
        sink.count_dropped(sequence_.observe(b.sequence));
        deliver(sink, b);
        v4l2_ioctl(fd_, VIDIOC_QBUF, &b);
        return {};
    }

    void disconnect() override {
        if (fd_ < 0) return;
        v4l2_buf_type type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
        v4l2_ioctl(fd_, VIDIOC_STREAMOFF, &type);
        for (const auto& [p, len] : maps_) v4l2_munmap(p, len);
        maps_.clear();
        v4l2_close(fd_);
        fd_ = -1;
    }

private:
    bool fail() {
        disconnect();
        return false;
    }
    void deliver(SampleSink& sink, const v4l2_buffer& b) {
        DepthFramePool& pool = sink.depth_pool();
        const DepthFrameHandle h = pool.acquire();
        if (!h.valid()) {
            sink.count_dropped(1);
            return;
        }
        DepthFrame& f = pool.frame(h);
        DepthDecodeOptions d;
        d.units_mm = o_.units_mm, d.stride_bytes = stride_;
        const auto* bytes = static_cast<const std::uint8_t*>(maps_[b.index].first);
        if (f.width != width_ || f.height != height_ ||
            !decode_depth(format_, std::span<const std::uint8_t>(bytes, b.bytesused), width_, height_, f.depth_mm, d).ok) {
            pool.release(h);  // a bad frame (truncated, or not the pool's size): counted, never a crash
            sink.count_dropped(1);
            return;
        }
        f.intrinsics = o_.intrinsics;
        Sample s;
        s.device_time = static_cast<Nanoseconds>(b.timestamp.tv_sec) * 1'000'000'000 + static_cast<Nanoseconds>(b.timestamp.tv_usec) * 1000;
        s.data.depth = h;
        sink.emit(0, s);
    }

    std::string id_;
    V4l2DepthOptions o_;
    int fd_ = -1;
    std::vector<std::pair<void*, std::size_t>> maps_;
    DepthPixelFormat format_ = DepthPixelFormat::z16;
    std::uint32_t width_ = 0, height_ = 0, stride_ = 0;
    FrameSequence sequence_;
};

}  // namespace

std::unique_ptr<Device> make_v4l2_depth_camera(std::string id, V4l2DepthOptions options) {
    return std::make_unique<V4l2DepthCamera>(std::move(id), std::move(options));
}

}  // namespace cave
