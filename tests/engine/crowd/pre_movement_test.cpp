// Pre-movement times (issue 33; RiMEA's test 5, ISO 20414's verification of the same): each
// walker stands until its own time, drawn from the distribution the scenario names, then
// sets off; the draws are seeded, and bad distributions are named.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "cave/core/config.hpp"
#include "cave/crowd/crowd_scenario.hpp"
#include "crowd_test_support.hpp"

namespace cave {
namespace {

// RiMEA test 5: ten people in an 8 x 5 m room with a 1 m door, pre-movement uniformly
// between 10 and 100 s.
Json room(const Json& pre_movement, int people = 10) {
    return Json{{"duration", 140.0},
                {"step", 0.05},
                {"stop_when_evacuated", true},
                {"walls", {{{0, 0}, {8, 0}}, {{0, 5}, {8, 5}}, {{0, 0}, {0, 5}}, {{8, 0}, {8, 2}}, {{8, 3}, {8, 5}}}},
                {"waypoints", {{"nodes", {{4, 2.5}, {{"portal", {{8, 2}, {8, 3}}}}, {12, 2.5}}}, {"edges", {{0, 1}, {1, 2}}}, {"destinations", {2}}}},
                {"agents",
                 {{{"count", people},
                   {"region", {{"min", {0.5, 0.5}}, {"max", {6.5, 4.5}}}},
                   {"kind", "walker"},
                   {"exit", true},
                   {"pre_movement", pre_movement}}}}};
}

std::vector<double> start_times(const CrowdScenario& sc) {
    std::vector<double> t;
    for (std::size_t i = 0; i < sc.crowd.size(); ++i) t.push_back(sc.crowd.start_at(i));
    return t;
}

TEST(PreMovement, EachWalkerStandsUntilItsTimeThenSetsOff) {
    CrowdScenario sc = load_crowd_scenario(JsonDocument{"rimea5.json", room({{"distribution", "uniform"}, {"min", 10}, {"max", 100}})}, 5);
    const std::vector<double> starts = start_times(sc);
    ASSERT_EQ(starts.size(), 10u);
    for (const double t : starts) {
        EXPECT_GE(t, 10.0);
        EXPECT_LE(t, 100.0);
    }
    EXPECT_GT(*std::max_element(starts.begin(), starts.end()) - *std::min_element(starts.begin(), starts.end()), 30.0) << "spread, not one time";
    // When each one first moved (0.05 m from where it stood).
    const std::vector<vec2> at_start(sc.crowd.positions().begin(), sc.crowd.positions().end());
    std::vector<double> moved(10, -1.0);
    for (int k = 0; k < 2200 && std::find(moved.begin(), moved.end(), -1.0) != moved.end(); ++k) {
        sc.crowd.step(0.05f);
        for (std::size_t i = 0; i < sc.crowd.size(); ++i)
            if (moved[i] < 0 && glm::length(sc.crowd.positions()[i] - at_start[i]) > 0.05f) moved[i] = sc.crowd.time();
    }
    for (std::size_t i = 0; i < 10; ++i) {
        EXPECT_GE(moved[i], starts[i]) << "walker " << i << " moved before its pre-movement time";
        EXPECT_LT(moved[i], starts[i] + 0.5) << "walker " << i << " set off late";
    }
}

TEST(PreMovement, TheDrawsAreSeededAndFollowTheirDistribution) {
    const Json uniform = {{"distribution", "uniform"}, {"min", 10}, {"max", 100}};
    const auto draw = [](const Json& pm, std::uint64_t seed, int people = 10) {
        return start_times(load_crowd_scenario(JsonDocument{"pm.json", room(pm, people)}, seed));
    };
    EXPECT_EQ(draw(uniform, 5), draw(uniform, 5));
    EXPECT_NE(draw(uniform, 5), draw(uniform, 6));
    EXPECT_EQ(draw({{"distribution", "fixed"}, {"value", 12.5}}, 1), std::vector<double>(10, 12.5));
    // A normal of mean 60 s, deviation 15 s, truncated to [30, 90]: 400 people.
    const std::vector<double> normal = draw({{"distribution", "normal"}, {"mean", 60}, {"sd", 15}, {"min", 30}, {"max", 90}}, 2, 400);
    double sum = 0;
    for (const double t : normal) {
        EXPECT_GE(t, 30.0);
        EXPECT_LE(t, 90.0);
        sum += t;
    }
    EXPECT_NEAR(sum / 400.0, 60.0, 2.0);
    // A log-normal: its median is exp(mu).
    std::vector<double> lognormal = draw({{"distribution", "lognormal"}, {"mu", std::log(45.0)}, {"sigma", 0.4}}, 3, 401);
    std::nth_element(lognormal.begin(), lognormal.begin() + 200, lognormal.end());
    EXPECT_NEAR(lognormal[200], 45.0, 4.0);
    // Without one: everyone sets off at once, as before.
    Json none = room(nullptr);
    none["agents"][0].erase("pre_movement");
    EXPECT_EQ(start_times(load_crowd_scenario(JsonDocument{"none.json", none}, 1)), std::vector<double>(10, 0.0));
}

TEST(PreMovement, ABadDistributionIsNamed) {
    const auto error = [](const Json& pm) { return test::load_error("bad.json", room(pm)); };
    EXPECT_NE(error({{"distribution", "weibull"}}).find("/agents/0/pre_movement/distribution"), std::string::npos)
        << error({{"distribution", "weibull"}});
    EXPECT_NE(error({{"distribution", "uniform"}, {"min", 50}, {"max", 10}}).find("must not be below min"), std::string::npos);
    EXPECT_NE(error({{"distribution", "fixed"}, {"value", -3}}).find("value"), std::string::npos);
    EXPECT_NE(error({{"distribution", "normal"}, {"mean", 60}, {"sd", 10}, {"spread", 2}}).find("spread"), std::string::npos);
    EXPECT_NE(error({{"distribution", "uniform"}, {"min", 5}, {"max", 10}}).find("no error"), std::string::npos);
}

}  // namespace
}  // namespace cave
