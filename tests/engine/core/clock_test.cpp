#include "cave/core/clock.hpp"

#include <gtest/gtest.h>

namespace cave {

TEST(FixedStepClock, RunsOneStepPerStepOfTime) {
    FixedStepClock clock;  // 10 ms
    EXPECT_EQ(clock.advance(5'000'000), 0);
    EXPECT_DOUBLE_EQ(clock.alpha(), 0.5);
    EXPECT_EQ(clock.advance(5'000'000), 1);
    EXPECT_DOUBLE_EQ(clock.alpha(), 0.0);
    EXPECT_EQ(clock.advance(35'000'000), 3);
    EXPECT_DOUBLE_EQ(clock.alpha(), 0.5);
    EXPECT_EQ(clock.steps_taken(), 4u);
    EXPECT_EQ(clock.simulation_time(), 40'000'000);
}

TEST(FixedStepClock, FrameRatesOfTheSameDurationTakeTheSameSteps) {
    for (int fps : {30, 60, 120, 144}) {
        FixedStepClock clock;
        Nanoseconds previous = 0;
        int steps = 0;
        for (int k = 1; k <= 2 * fps; ++k) {
            const Nanoseconds end = (static_cast<Nanoseconds>(k) * 1'000'000'000 + fps / 2) / fps;
            steps += clock.advance(end - previous);
            previous = end;
        }
        EXPECT_EQ(steps, 200) << fps << " Hz";
    }
}

TEST(FixedStepClock, CatchUpLimitDropsWholeStepsAndCountsThem) {
    FixedStepClock clock({10'000'000, 4});
    EXPECT_EQ(clock.advance(105'000'000), 4);  // 10.5 steps due, 4 allowed
    EXPECT_EQ(clock.dropped_time(), 60'000'000);
    EXPECT_DOUBLE_EQ(clock.alpha(), 0.5);  // the fraction survives
    EXPECT_EQ(clock.advance(5'000'000), 1);
}

TEST(FixedStepClock, NegativeFrameTimeRunsNothing) {
    FixedStepClock clock;
    EXPECT_EQ(clock.advance(-50'000'000), 0);
    EXPECT_EQ(clock.steps_taken(), 0u);
}

TEST(FixedStepClock, RejectsInvalidConfig) {
    EXPECT_THROW(FixedStepClock({0, 4}), std::invalid_argument);
    EXPECT_THROW(FixedStepClock({10, 0}), std::invalid_argument);
}

TEST(FixedStepClock, DrivenByManualTimeSource) {
    ManualTimeSource time(1'000'000'000);
    FixedStepClock clock;
    EXPECT_EQ(clock.advance_from(time), 0);  // first call only takes the reading
    time.advance(25'000'000);
    EXPECT_EQ(clock.advance_from(time), 2);
    time.set(time.now() + 5'000'000);
    EXPECT_EQ(clock.advance_from(time), 1);
}

TEST(SteadyTimeSource, IsMonotonic) {
    SteadyTimeSource s;
    const Nanoseconds a = s.now();
    EXPECT_GE(s.now(), a);
}

TEST(Clock, SecondsConversionRounds) {
    EXPECT_EQ(seconds_to_ns(0.01), 10'000'000);
    EXPECT_EQ(seconds_to_ns(1.0 / 3.0), 333'333'333);
    EXPECT_DOUBLE_EQ(ns_to_seconds(1'500'000'000), 1.5);
}

}  // namespace cave
