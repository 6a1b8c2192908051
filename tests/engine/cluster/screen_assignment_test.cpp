#include <gtest/gtest.h>

#include "cave/cluster/screen_assignment.hpp"
#include "cave/core/config.hpp"

namespace cave {
namespace {

DisplayConfig five_screens(const std::string& floor_node = "") {
    std::string screens;
    const char* names[] = {"front", "left", "right", "back", "floor"};
    for (int i = 0; i < 5; ++i) {
        screens += std::string(i ? "," : "") + R"({"name": ")" + names[i] +
                   R"(", "lower_left": [0,0,-1], "lower_right": [1,0,-1], "upper_left": [0,1,-1], "viewport": [)" + std::to_string(i * 10) +
                   ",0,10,10]" + (i == 4 && !floor_node.empty() ? ", \"node\": " + floor_node : std::string()) + "}";
    }
    return parse_display_config(parse_json(R"({"output": {"width": 50, "height": 10}, "screens": [)" + screens + "]}", "five.json"));
}

TEST(ScreenAssignment, RoundRobinOverTheRenderRanks) {
    const DisplayConfig d = five_screens();
    EXPECT_EQ(assign_screens(d, 3, "five.json"), (std::vector<std::uint32_t>{1, 2, 1, 2, 1}));
    EXPECT_EQ(assign_screens(d, 6, "five.json"), (std::vector<std::uint32_t>{1, 2, 3, 4, 5}));
    EXPECT_EQ(assign_screens(d, 1, "five.json"), (std::vector<std::uint32_t>{0, 0, 0, 0, 0}));  // the master alone draws all
    EXPECT_EQ(screens_of_rank(d, assign_screens(d, 3, "five.json"), 2), (std::vector<std::string>{"left", "back"}));
    EXPECT_TRUE(screens_of_rank(d, assign_screens(d, 3, "five.json"), 0).empty());
}

TEST(ScreenAssignment, AScreensNodeWinsAndDoesNotShiftTheOthers) {
    const DisplayConfig d = five_screens("0");
    ASSERT_EQ(d.screens[4].node, 0u);
    EXPECT_EQ(assign_screens(d, 3, "five.json"), (std::vector<std::uint32_t>{1, 2, 1, 2, 0}));
}

TEST(ScreenAssignment, ANodeOutsideTheJobNamesFileAndField) {
    const DisplayConfig d = five_screens("7");
    try {
        assign_screens(d, 4, "five.json");
        FAIL();
    } catch (const ConfigError& e) {
        EXPECT_EQ(std::string(e.what()), "five.json: /screens/4/node: screen \"floor\" is on node 7, but the job has ranks 0..3");
    }
    EXPECT_THROW(five_screens("-1"), ConfigError);
}

}  // namespace
}  // namespace cave
