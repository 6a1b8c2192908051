// Body sizes by group (issue 33's demographics): a group's "radius" may be a distribution,
// as its "speed" may, and each person then draws their own -- seeded, within the range
// given, and refused where a body could come out with no size.
#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>

#include "cave/core/config.hpp"
#include "cave/crowd/crowd_scenario.hpp"
#include "crowd_test_support.hpp"

namespace cave {
namespace {

Json hall(const Json& radius) {
    return Json{{"duration", 10.0},
                {"agents",
                 {{{"count", 200},
                   {"region", {{"min", {0, 0}}, {"max", {40, 40}}}},
                   {"kind", "standing"},
                   {"speed", {{"distribution", "normal"}, {"mean", 1.3}, {"sd", 0.2}, {"min", 0.6}, {"max", 1.8}}},
                   {"radius", radius}}}}};
}

std::vector<float> radii(const CrowdScenario& sc) { return {sc.crowd.radii().begin(), sc.crowd.radii().end()}; }

TEST(BodySize, EachPersonOfAGroupDrawsTheirOwnWithinItsRange) {
    const Json adults = {{"distribution", "normal"}, {"mean", 0.23}, {"sd", 0.02}, {"min", 0.18}, {"max", 0.28}};
    const CrowdScenario sc = load_crowd_scenario(JsonDocument{"hall.json", hall(adults)}, 4);
    const std::vector<float> r = radii(sc);
    ASSERT_EQ(r.size(), 200u);
    EXPECT_GE(*std::min_element(r.begin(), r.end()), 0.18f);
    EXPECT_LE(*std::max_element(r.begin(), r.end()), 0.28f);
    const float mean = std::accumulate(r.begin(), r.end(), 0.0f) / static_cast<float>(r.size());
    EXPECT_NEAR(mean, 0.23f, 0.005f);
    EXPECT_GT(std::count_if(r.begin(), r.end(), [&](float x) { return x != r[0]; }), 150) << "each their own";
    EXPECT_EQ(radii(load_crowd_scenario(JsonDocument{"hall.json", hall(adults)}, 4)), r) << "seeded";
    // A plain number is everyone's, as before.
    const std::vector<float> same = radii(load_crowd_scenario(JsonDocument{"hall.json", hall(0.2)}, 4));
    EXPECT_TRUE(std::all_of(same.begin(), same.end(), [](float x) { return x == 0.2f; }));
}

TEST(BodySize, ADistributionThatCouldDrawNoBodyIsRefused) {
    const auto error = [](const Json& radius) { return test::load_error("hall.json", hall(radius)); };
    const std::string zero = error({{"distribution", "uniform"}, {"min", 0}, {"max", 0.3}});
    EXPECT_NE(zero.find("/agents/0/radius/min"), std::string::npos) << zero;
    EXPECT_NE(error({{"distribution", "normal"}, {"mean", 0.25}, {"sd", 0.02}}).find("/agents/0/radius"), std::string::npos)
        << "a normal needs its min";
    EXPECT_NE(error({{"distribution", "fixed"}, {"value", 0}}).find("/agents/0/radius/value"), std::string::npos);
    EXPECT_EQ(error({{"distribution", "fixed"}, {"value", 0.3}}), "no error");
}

}  // namespace
}  // namespace cave
