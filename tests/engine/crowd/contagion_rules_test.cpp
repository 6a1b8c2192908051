// The contagion rules and determinism (fast; also run under the sanitizers).
#include <gtest/gtest.h>

#include <cmath>

#include "cave/core/job_system.hpp"
#include "crowd_test_support.hpp"

namespace cave {
namespace {

using test::run_scenario_json;
using test::spatial;

TEST(ContagionModel, StrategiesMoveAsThePaperSays) {
    // Strong: copy. Steps: one step of {-1, 0, 1} towards the perceived mood, never two.
    EXPECT_EQ(contagion_result(ContagionStrategy::strong, 1.0f, -1.0f, 0.5f), -1.0f);
    EXPECT_EQ(contagion_result(ContagionStrategy::steps, 1.0f, -1.0f, 0.5f), 0.0f);  // the paper's example
    EXPECT_EQ(contagion_result(ContagionStrategy::steps, -1.0f, 1.0f, 0.5f), 0.0f);
    EXPECT_EQ(contagion_result(ContagionStrategy::steps, 0.0f, 1.0f, 0.5f), 1.0f);
    EXPECT_EQ(contagion_result(ContagionStrategy::steps, 1.0f, 1.0f, 0.5f), 1.0f);
    for (float self : {-1.0f, 0.0f, 1.0f})
        for (float other : {-1.0f, 0.0f, 1.0f}) EXPECT_LE(std::fabs(contagion_result(ContagionStrategy::steps, self, other, 0.5f) - self), 1.0f);
    EXPECT_FLOAT_EQ(contagion_result(ContagionStrategy::continuous, 0.0f, -1.0f, 0.25f), -0.25f);
}

TEST(ContagionModel, SameSeedSameStateOnOneAndTwoThreads) {
    Json scenario = spatial(180.0, 8.0);
    scenario["avoidance"]["enabled"] = true;  // moving agents: avoidance and perception both in play
    scenario["agents"][1]["count"] = 3000;  // enough agents for several parallel chunks
    JobSystem one(1), two(2);
    const CrowdRunResult a = run_scenario_json(scenario, 42, &one);
    const CrowdRunResult b = run_scenario_json(scenario, 42, &two);
    const CrowdRunResult c = run_scenario_json(scenario, 43, &two);
    EXPECT_EQ(a.state_hash, b.state_hash);
    EXPECT_EQ(a.contagions, b.contagions);
    EXPECT_NE(a.state_hash, c.state_hash);
}

}  // namespace
}  // namespace cave
