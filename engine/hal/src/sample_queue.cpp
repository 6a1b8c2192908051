#include "cave/hal/sample_queue.hpp"

#include <stdexcept>

namespace cave {

SampleQueue::SampleQueue(std::uint32_t capacity) : cells_(new Cell[capacity]), mask_(capacity - 1) {
    if (capacity < 2 || (capacity & (capacity - 1)) != 0) throw std::invalid_argument("SampleQueue: capacity must be a power of two >= 2");
    for (std::uint32_t i = 0; i < capacity; ++i) cells_[i].sequence.store(i, std::memory_order_relaxed);
}

bool SampleQueue::try_push(const Sample& s) {
    std::uint64_t pos = tail_.load(std::memory_order_relaxed);
    for (;;) {
        Cell& cell = cells_[pos & mask_];
        const std::uint64_t seq = cell.sequence.load(std::memory_order_acquire);
        const auto diff = static_cast<std::int64_t>(seq - pos);
        if (diff == 0) {
            if (tail_.compare_exchange_weak(pos, pos + 1, std::memory_order_relaxed)) {
                cell.sample = s;
                cell.sequence.store(pos + 1, std::memory_order_release);
                return true;
            }
        } else if (diff < 0) {
            return false;  // full
        } else {
            pos = tail_.load(std::memory_order_relaxed);
        }
    }
}

bool SampleQueue::pop(Sample& out) {
    std::uint64_t pos = head_.load(std::memory_order_relaxed);
    for (;;) {
        Cell& cell = cells_[pos & mask_];
        const std::uint64_t seq = cell.sequence.load(std::memory_order_acquire);
        const auto diff = static_cast<std::int64_t>(seq - (pos + 1));
        if (diff == 0) {
            if (head_.compare_exchange_weak(pos, pos + 1, std::memory_order_relaxed)) {
                out = cell.sample;
                cell.sequence.store(pos + mask_ + 1, std::memory_order_release);
                return true;
            }
        } else if (diff < 0) {
            return false;  // empty
        } else {
            pos = head_.load(std::memory_order_relaxed);
        }
    }
}

void SampleQueue::push(const Sample& s) {
    while (!try_push(s)) {
        Sample oldest;
        if (pop(oldest)) {
            dropped_.fetch_add(1, std::memory_order_relaxed);
            if (on_drop_) on_drop_(oldest);
        }
    }
}

}  // namespace cave
