// Which screens go to which monitor: the display config's "monitor" (a name or an index),
// the plan of one window per monitor, a missing monitor's error, and where a screen's
// viewport lands in its monitor's window.
#include <gtest/gtest.h>

#include "cave/core/config.hpp"
#include "cave/display/monitor_outputs.hpp"

namespace cave {
namespace {

Json walls(const std::vector<Json>& monitors) {
    Json screens = Json::array();
    const char* names[] = {"left", "front", "right", "floor"};
    for (std::size_t i = 0; i < monitors.size(); ++i) {
        const double x = static_cast<double>(i);
        Json s = {{"name", names[i]},
                  {"lower_left", {x, 0, -1}},
                  {"lower_right", {x + 1, 0, -1}},
                  {"upper_left", {x, 1, -1}},
                  {"viewport", {768 * i, 0, 768, 768}}};
        if (!monitors[i].is_null()) s["monitor"] = monitors[i];
        screens.push_back(s);
    }
    return {{"name", "walls"}, {"output", {{"width", 768 * monitors.size()}, {"height", 768}}}, {"screens", screens}};
}

DisplayConfig parse(const Json& j) { return parse_display_config(JsonDocument{"walls.json", j}); }

const std::vector<MonitorInfo> three = {
    {"DP-1", {0, 0, 1024, 768}, true}, {"DP-2", {1024, 0, 1024, 768}, false}, {"HDMI-A-0", {2048, 0, 1024, 768}, false}};

}  // namespace

TEST(MonitorOutputs, ScreensNameTheirMonitorByNameOrIndex) {
    const DisplayConfig d = parse(walls({"DP-2", 2, nullptr}));
    ASSERT_TRUE(d.screens[0].monitor);
    EXPECT_EQ(d.screens[0].monitor->name, "DP-2");
    EXPECT_EQ(d.screens[0].monitor->text(), "\"DP-2\"");
    ASSERT_TRUE(d.screens[1].monitor);
    EXPECT_TRUE(d.screens[1].monitor->name.empty());
    EXPECT_EQ(d.screens[1].monitor->index, 2u);
    EXPECT_EQ(d.screens[1].monitor->text(), "#2");
    EXPECT_FALSE(d.screens[2].monitor);
    for (const Json& bad : {Json(""), Json(-1), Json(1.5), Json::array()}) {
        try {
            (void)parse(walls({bad}));
            ADD_FAILURE() << bad.dump() << " was taken";
        } catch (const ConfigError& e) {
            EXPECT_NE(std::string(e.what()).find("/screens/0/monitor"), std::string::npos) << e.what();
        }
    }
}

TEST(MonitorOutputs, OneWindowPerMonitorWithTheScreensThatNameIt) {
    // left and right on one projector (side by side), front on another, the floor unplaced.
    const DisplayConfig d = parse(walls({"DP-1", "HDMI-A-0", 0, nullptr}));
    const MonitorPlan plan = plan_monitor_outputs(d, three);
    ASSERT_EQ(plan.outputs.size(), 2u);
    EXPECT_EQ(plan.outputs[0].monitor, 0u);
    EXPECT_EQ(plan.outputs[0].screens, (std::vector<std::size_t>{0, 2}));
    EXPECT_EQ(plan.outputs[0].bounds.x, 0);
    EXPECT_EQ(plan.outputs[0].bounds.width, 3u * 768u) << "from the left wall's left to the right wall's right";
    EXPECT_EQ(plan.outputs[1].monitor, 2u);
    EXPECT_EQ(plan.outputs[1].screens, (std::vector<std::size_t>{1}));
    EXPECT_EQ(plan.outputs[1].bounds.x, 768);
    EXPECT_EQ(plan.unplaced, (std::vector<std::size_t>{3}));
    EXPECT_EQ(desktop_bounds(three).width, 3072u);
    EXPECT_EQ(desktop_bounds(three).height, 768u);
}

TEST(MonitorOutputs, AMonitorThatIsNotThereIsNamedWithThoseThereAre) {
    try {
        (void)plan_monitor_outputs(parse(walls({"DP-1", "DP-7"})), three);
        ADD_FAILURE() << "no error";
    } catch (const MonitorError& e) {
        EXPECT_EQ(std::string(e.what()),
                  "screen \"front\" of display \"walls\" names monitor \"DP-7\", which is not there; the monitors here: 0 \"DP-1\" "
                  "1024x768+0+0 (primary), 1 \"DP-2\" 1024x768+1024+0, 2 \"HDMI-A-0\" 1024x768+2048+0");
    }
    EXPECT_THROW((void)plan_monitor_outputs(parse(walls({3})), three), MonitorError);
    EXPECT_THROW((void)plan_monitor_outputs(parse(walls({0})), {}), MonitorError);
    EXPECT_EQ(describe_monitors({}), "none");
    std::size_t index = 9;
    EXPECT_EQ(find_monitor(MonitorRef{"HDMI-A-0", 0}, three, &index), &three[2]);
    EXPECT_EQ(index, 2u);
    EXPECT_EQ(find_monitor(MonitorRef{"", 1}, three), &three[1]);
}

TEST(MonitorOutputs, ViewportsLandInTheirWindowScaledToTheMonitor) {
    // The same size: moved, to the pixel.
    const PixelRect same = place_in_window({1024, 0, 1024, 768}, {1024, 0, 1024, 768}, 1024, 768);
    EXPECT_EQ(same.x, 0);
    EXPECT_EQ(same.width, 1024u);
    // A 768 x 768 wall on a 1024 x 768 projector fills it (the projector's pixels are what
    // lands on the wall); two walls side by side share it at their proportions.
    const PixelRect filled = place_in_window({768, 0, 768, 768}, {768, 0, 768, 768}, 1024, 768);
    EXPECT_EQ(filled.x, 0);
    EXPECT_EQ(filled.width, 1024u);
    EXPECT_EQ(filled.height, 768u);
    const PixelRect second = place_in_window({768, 0, 768, 768}, {0, 0, 1536, 768}, 1024, 768);
    EXPECT_EQ(second.x, 512);
    EXPECT_EQ(second.width, 512u);
}

}  // namespace cave
