#pragma once
// A bounded lock-free queue of samples between a device thread and the simulation
// (Vyukov's bounded MPMC ring: a sequence number per cell, CAS on the ends). When it is
// full the producer drops the *oldest* sample itself -- it pops one as a consumer would --
// and counts it, so a slow simulation loses old input, never blocks a device thread and
// never loses the newest state. `on_drop` lets the owner release what a dropped sample
// holds (a depth frame).
#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>

#include "cave/hal/sample.hpp"

namespace cave {

class SampleQueue {
public:
    explicit SampleQueue(std::uint32_t capacity_pow2 = 1024);

    void push(const Sample& s);  // never blocks; drops the oldest when full
    bool pop(Sample& out);
    std::uint64_t dropped() const { return dropped_.load(std::memory_order_relaxed); }
    std::uint32_t capacity() const { return mask_ + 1; }
    void set_on_drop(std::function<void(const Sample&)> f) { on_drop_ = std::move(f); }

private:
    bool try_push(const Sample& s);
    struct Cell {
        std::atomic<std::uint64_t> sequence;
        Sample sample;
    };
    std::unique_ptr<Cell[]> cells_;
    std::uint32_t mask_;
    alignas(64) std::atomic<std::uint64_t> head_{0};  // next to pop
    alignas(64) std::atomic<std::uint64_t> tail_{0};  // next to push
    alignas(64) std::atomic<std::uint64_t> dropped_{0};
    std::function<void(const Sample&)> on_drop_;
};

}  // namespace cave
