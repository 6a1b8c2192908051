#include "cave/hal/depth_frame_pool.hpp"

#include <cassert>

namespace cave {

DepthFramePool::DepthFramePool(std::uint32_t frames, std::uint32_t width, std::uint32_t height) : slots_(frames) {
    free_.reserve(frames);
    for (std::uint32_t i = 0; i < frames; ++i) {
        slots_[i].frame.width = width;
        slots_[i].frame.height = height;
        slots_[i].frame.depth_mm.assign(static_cast<std::size_t>(width) * height, 0);
        free_.push_back(frames - 1 - i);
    }
}

DepthFrameHandle DepthFramePool::acquire() {
    std::lock_guard lock(free_mutex_);
    if (free_.empty()) return {};
    const std::uint32_t i = free_.back();
    free_.pop_back();
    slots_[i].refs.store(1, std::memory_order_relaxed);
    return {i};
}

void DepthFramePool::retain(DepthFrameHandle h) {
    if (h.valid()) slots_[h.index].refs.fetch_add(1, std::memory_order_relaxed);
}

void DepthFramePool::release(DepthFrameHandle h) {
    if (!h.valid()) return;
    if (slots_[h.index].refs.fetch_sub(1, std::memory_order_acq_rel) == 1) {
        std::lock_guard lock(free_mutex_);
        free_.push_back(h.index);
    }
}

std::uint32_t DepthFramePool::in_use() const {
    std::lock_guard lock(free_mutex_);
    return capacity() - static_cast<std::uint32_t>(free_.size());
}

}  // namespace cave
