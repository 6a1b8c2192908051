#include "cave/ecs/schedule.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace cave {

TEST(Schedule, RunsPhasesInOrderAndSystemsByOrderThenRegistration) {
    Schedule s;
    World w;
    std::vector<std::string> ran;
    auto record = [&](std::string name) { return [&ran, name](World&, const FrameContext&) { ran.push_back(name); }; };
    s.add(Phase::presentation, "present", record("present"));
    s.add(Phase::fixed_update, "physics", record("physics"), 10);
    s.add(Phase::fixed_update, "behaviours", record("behaviours"), 0);
    s.add(Phase::fixed_update, "crowd", record("crowd"), 10);  // same order: registration decides
    s.add(Phase::input, "input", record("input"));
    s.add(Phase::late_update, "transforms", record("transforms"));
    FixedStepClock clock;
    EXPECT_EQ(s.run_frame(w, clock, 10'000'000), 1);
    EXPECT_EQ(ran, (std::vector<std::string>{"input", "behaviours", "physics", "crowd", "transforms", "present"}));
}

TEST(Schedule, FixedUpdateRunsOncePerStepWithStepTime) {
    Schedule s;
    World w;
    std::vector<double> times;
    double dt = 0;
    s.add(Phase::fixed_update, "sim", [&](World&, const FrameContext& c) {
        times.push_back(c.time);
        dt = c.dt;
    });
    FixedStepClock clock;
    EXPECT_EQ(s.run_frame(w, clock, 35'000'000), 3);
    EXPECT_EQ(s.run_frame(w, clock, 5'000'000), 1);
    ASSERT_EQ(times.size(), 4u);
    EXPECT_DOUBLE_EQ(times[3], 0.03);
    EXPECT_DOUBLE_EQ(dt, 0.01);
    EXPECT_EQ(s.frames_run(), 2u);
}

TEST(Schedule, DeferredCommandsAreVisibleToTheNextSystem) {
    Schedule s;
    World w;
    const Entity e = w.create();
    bool seen = false;
    s.add(Phase::fixed_update, "spawn", [&](World& world, const FrameContext&) { world.commands().add(e, 7); });
    s.add(Phase::fixed_update, "check", [&](World& world, const FrameContext&) { seen = world.has<int>(e); });
    s.run_phase(Phase::fixed_update, w, {});
    EXPECT_TRUE(seen);
}

TEST(Schedule, NamesAreUniqueAndRemovable) {
    Schedule s;
    s.add(Phase::input, "a", [](World&, const FrameContext&) {});
    EXPECT_THROW(s.add(Phase::late_update, "a", [](World&, const FrameContext&) {}), std::invalid_argument);
    EXPECT_THROW(s.add(Phase::input, "empty", SystemFn{}), std::invalid_argument);
    EXPECT_TRUE(s.remove("a"));
    EXPECT_FALSE(s.remove("a"));
    EXPECT_TRUE(s.systems(Phase::input).empty());
}

}  // namespace cave
