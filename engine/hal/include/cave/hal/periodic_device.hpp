#pragma once
// A polled device that makes a sample at a fixed rate on the simulation clock, the first
// when it connects: the base of the simulated devices (the HAL's, and the game's
// engine-rendered Kinect). Subclasses make one sample in produce().
#include <cstdint>
#include <string>

#include "cave/hal/device.hpp"

namespace cave {

class PeriodicDevice : public Device {
public:
    PeriodicDevice(std::string id, double rate_hz) : id_(std::move(id)), period_(static_cast<Nanoseconds>(1e9 / rate_hz)) {}
    std::string id() const override { return id_; }
    bool connect(std::string&) override {
        next_ = -1;
        return true;
    }
    void disconnect() override {}
    bool threaded() const override { return false; }
    ReadResult read(SampleSink& sink, Nanoseconds now, Nanoseconds) override {
        if (next_ < 0) next_ = now, start_ = now;
        while (next_ <= now) {
            produce(sink, next_, next_ - start_);
            next_ += period_;
        }
        return {};
    }

protected:
    // `t` is the host time the sample is due, `since` the time since the device came up.
    virtual void produce(SampleSink& sink, Nanoseconds t, Nanoseconds since) = 0;
    // Stamps a sample with its due time and the stream's next sequence number.
    void emit_at(SampleSink& sink, std::uint16_t stream, Sample& s, Nanoseconds t) {
        s.host_time = t;
        s.sequence = sequence_[stream]++;
        sink.emit_recorded(stream, s);
    }
    // A free depth frame from the sink's pool; none (the consumer holds them all): the frame
    // is dropped, counted, and its sequence number skipped so the gap shows.
    DepthFrameHandle acquire_depth_frame(SampleSink& sink, std::uint16_t stream) {
        const DepthFrameHandle h = sink.depth_pool().acquire();
        if (!h.valid()) {
            sink.count_dropped(1);
            ++sequence_[stream];
        }
        return h;
    }

private:
    std::string id_;
    Nanoseconds period_;
    Nanoseconds next_ = -1, start_ = 0;
    std::uint32_t sequence_[4] = {};
};

}  // namespace cave
