#include "cave/core/clock.hpp"

#include <stdexcept>

namespace cave {

Nanoseconds SteadyTimeSource::now() const {
    return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

FixedStepClock::FixedStepClock(FixedStepConfig config) : config_(config) {
    if (config_.step <= 0) throw std::invalid_argument("FixedStepClock: step must be positive");
    if (config_.max_catch_up_steps < 1) throw std::invalid_argument("FixedStepClock: max_catch_up_steps must be >= 1");
}

int FixedStepClock::advance(Nanoseconds frame_time) {
    if (frame_time < 0) frame_time = 0;  // a clock that went backwards runs no steps
    accumulator_ += frame_time;
    Nanoseconds steps = accumulator_ / config_.step;
    if (steps > config_.max_catch_up_steps) {
        // Spiral-of-death guard: run the maximum and drop the rest whole steps, keeping
        // the fractional remainder so alpha stays meaningful.
        const Nanoseconds excess = steps - config_.max_catch_up_steps;
        dropped_ += excess * config_.step;
        accumulator_ -= excess * config_.step;
        steps = config_.max_catch_up_steps;
    }
    accumulator_ -= steps * config_.step;
    steps_taken_ += static_cast<std::uint64_t>(steps);
    return static_cast<int>(steps);
}

int FixedStepClock::advance_from(const TimeSource& source) {
    const Nanoseconds now = source.now();
    const Nanoseconds dt = has_last_now_ ? now - last_now_ : 0;
    last_now_ = now;
    has_last_now_ = true;
    return advance(dt);
}

double FixedStepClock::alpha() const { return static_cast<double>(accumulator_) / static_cast<double>(config_.step); }

}  // namespace cave
