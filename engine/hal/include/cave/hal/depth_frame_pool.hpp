#pragma once
// Depth frames are large (640 x 480 x 2 bytes = 600 KiB), so they are not copied through
// the queues: a fixed pool of frames, allocated once, handed out by index with a
// reference count. A device acquires a free frame, fills it and sends its handle; whoever
// is last to release it returns it to the pool. No allocation in steady state; an empty
// pool (the consumer holds every frame) makes acquire fail, which the device counts as a
// dropped frame rather than blocking.
#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <span>
#include <vector>

#include "cave/hal/lens_model.hpp"
#include "cave/hal/sample.hpp"

namespace cave {

// A depth camera's intrinsics: the pinhole and, when calibrated, its lens distortion.
using DepthIntrinsics = LensModel;

struct DepthFrame {
    std::uint32_t width = 0, height = 0;
    DepthIntrinsics intrinsics;
    std::vector<std::uint16_t> depth_mm;  // width * height, row-major from the top-left; 0 = no reading
};

class DepthFramePool {
public:
    DepthFramePool(std::uint32_t frames, std::uint32_t width, std::uint32_t height);

    DepthFrameHandle acquire();  // invalid handle when none is free
    void retain(DepthFrameHandle h);
    void release(DepthFrameHandle h);
    DepthFrame& frame(DepthFrameHandle h) { return slots_[h.index].frame; }
    const DepthFrame& frame(DepthFrameHandle h) const { return slots_[h.index].frame; }
    std::uint32_t capacity() const { return static_cast<std::uint32_t>(slots_.size()); }
    std::uint32_t in_use() const;

private:
    struct Slot {
        DepthFrame frame;
        std::atomic<std::uint32_t> refs{0};
    };
    std::vector<Slot> slots_;
    mutable std::mutex free_mutex_;  // guards free_ (acquire/release are per frame, not per pixel)
    std::vector<std::uint32_t> free_;
};

}  // namespace cave
