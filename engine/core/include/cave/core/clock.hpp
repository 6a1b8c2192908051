#pragma once
// Time for the engine: one source of "now" that real time or replay drives, and the
// fixed-step accumulator that turns presentation frames into simulation steps.
#include <chrono>
#include <cstdint>

namespace cave {

// Durations are kept as integer nanoseconds so that accumulating frames never drifts and
// the number of steps for a given sequence of frame times is the same on every machine.
using Nanoseconds = std::int64_t;

constexpr Nanoseconds seconds_to_ns(double s) { return static_cast<Nanoseconds>(s * 1e9 + (s >= 0 ? 0.5 : -0.5)); }
constexpr double ns_to_seconds(Nanoseconds ns) { return static_cast<double>(ns) * 1e-9; }

// Where "now" comes from. The simulation never asks the OS for the time directly.
class TimeSource {
public:
    virtual ~TimeSource() = default;
    virtual Nanoseconds now() const = 0;
};

// The host's monotonic clock.
class SteadyTimeSource final : public TimeSource {
public:
    Nanoseconds now() const override;
};

// A clock that only moves when told to: replay, tests and headless runs drive it.
class ManualTimeSource final : public TimeSource {
public:
    explicit ManualTimeSource(Nanoseconds start = 0) : now_(start) {}
    Nanoseconds now() const override { return now_; }
    void set(Nanoseconds t) { now_ = t; }
    void advance(Nanoseconds dt) { now_ += dt; }

private:
    Nanoseconds now_;
};

struct FixedStepConfig {
    Nanoseconds step = 10'000'000;  // 10 ms, the PBD paper's time step
    int max_catch_up_steps = 8;  // per frame; beyond that, time is dropped (and counted)
};

// Accumulator for a fixed simulation step (Glenn Fiedler's "Fix Your Timestep").
// Each presentation frame calls advance(frame_time) and runs the returned number of
// steps; alpha() says how far presentation is between the last two simulation states.
class FixedStepClock {
public:
    explicit FixedStepClock(FixedStepConfig config = {});

    // Adds a frame's elapsed time; returns how many fixed steps to run now.
    int advance(Nanoseconds frame_time);

    // Convenience: measures the frame time from a time source (first call yields 0 steps).
    int advance_from(const TimeSource& source);

    double alpha() const;  // [0, 1): accumulator / step
    Nanoseconds step() const { return config_.step; }
    double step_seconds() const { return ns_to_seconds(config_.step); }
    std::uint64_t steps_taken() const { return steps_taken_; }
    Nanoseconds simulation_time() const { return static_cast<Nanoseconds>(steps_taken_) * config_.step; }
    Nanoseconds dropped_time() const { return dropped_; }  // lost to the catch-up limit

private:
    FixedStepConfig config_;
    Nanoseconds accumulator_ = 0;
    Nanoseconds dropped_ = 0;
    std::uint64_t steps_taken_ = 0;
    Nanoseconds last_now_ = 0;
    bool has_last_now_ = false;
};

}  // namespace cave
