// The action map against hand-computed values: dead zone, sensitivity, gravity, snap,
// invert, several bindings per action, relative axes, and the head-pose source.
#include <gtest/gtest.h>

#include "cave/input/action_map.hpp"
#include "test_paths.hpp"

using namespace cave;

namespace {

// A hub stream table as devices would declare it.
std::vector<HubStream> streams() {
    std::vector<HubStream> s;
    s.push_back({"keyboard", 0, {"keys", SampleKind::buttons, 0, "", {"A", "D", "W", "S", "Space"}, "-"}});
    s.push_back({"gamepad.0", 1, {"axes", SampleKind::axes, 60, "", {"left_x", "left_y"}, "axis"}});
    s.push_back({"mouse", 2, {"motion", SampleKind::axes, 0, "counts", {"dx", "dy"}, "-", true}});
    s.push_back({"gpio.extinguisher", 3, {"lever", SampleKind::gpio_event, 0, ""}});
    s.push_back({"wiimote.0", 4, {"buttons", SampleKind::buttons, 100, "", {"2", "1", "B", "A"}, "button"}});
    s.push_back({"head.0", 5, {"pose", SampleKind::pose, 30, "m"}});
    s.push_back({"wiimote.0", 4, {"aim", SampleKind::pose, 100, "m"}});
    s.push_back({"kinect.0", 5, {"head", SampleKind::pose, 30, "m"}});
    s.push_back({"kinect.1", 6, {"head", SampleKind::pose, 30, "m"}});
    return s;
}

Sample keys(std::uint32_t mask) {
    Sample s;
    s.stream = 0;
    s.kind = SampleKind::buttons;
    s.data.buttons = mask;
    return s;
}
constexpr std::uint32_t key_a = 1, key_d = 2;

Sample stick(float x, float y) {
    Sample s;
    s.stream = 1;
    s.kind = SampleKind::axes;
    s.data.axes.count = 2;
    s.data.axes.value[0] = x;
    s.data.axes.value[1] = y;
    return s;
}

ActionMap make(const std::string& json) {
    ActionMap m(parse_action_map(parse_json(json, "test.json")));
    m.bind(streams());
    return m;
}

}  // namespace

TEST(ActionMap, DigitalAxisRisesWithSensitivityFallsWithGravityAndSnaps) {
    ActionMap m = make(R"({"axes": [{"name": "MoveX", "sensitivity": 3, "gravity": 2, "snap": true,
        "bindings": [{"positive": "keyboard.D", "negative": "keyboard.A"}]}]})");
    EXPECT_TRUE(m.unbound().empty());
    m.feed(keys(key_d));
    const float rising[] = {0.3f, 0.6f, 0.9f, 1.0f, 1.0f};  // 3 units/s, 0.1 s steps, clamped at 1
    for (float expect : rising) {
        m.update(0.1);
        EXPECT_NEAR(m.axis("MoveX"), expect, 1e-6f);
    }
    m.feed(keys(0));
    m.update(0.1);
    EXPECT_NEAR(m.axis("MoveX"), 0.8f, 1e-6f);  // gravity 2 units/s
    m.update(0.1);
    EXPECT_NEAR(m.axis("MoveX"), 0.6f, 1e-6f);
    m.feed(keys(key_a));  // the other way: snap to 0, then 3 units/s down
    m.update(0.1);
    EXPECT_NEAR(m.axis("MoveX"), -0.3f, 1e-6f);
    m.feed(keys(key_a | key_d));  // both: no direction, gravity
    m.update(0.1);
    EXPECT_NEAR(m.axis("MoveX"), -0.1f, 1e-6f);
}

TEST(ActionMap, AnalogDeadZoneRescalesAndSensitivityClamps) {
    ActionMap m = make(R"({"axes": [{"name": "MoveX", "dead_zone": 0.2, "sensitivity": 1.5, "invert": true,
        "bindings": [{"axis": "gamepad.0.axis.left_x"}]}]})");
    const std::pair<float, float> cases[] = {{0.1f, 0.0f}, {-0.2f, 0.0f}, {0.6f, -0.75f}, {-0.5f, 0.5625f}, {1.0f, -1.0f}};
    for (auto [raw, expect] : cases) {
        m.feed(stick(raw, 0));
        m.update(0.01);
        // (|x| - 0.2) / 0.8 * 1.5, inverted: 0.6 -> 0.75 -> -0.75; -0.5 -> 0.5625; 1.0 -> 1.875 clamped
        EXPECT_NEAR(m.axis("MoveX"), expect, 1e-6f) << raw;
    }
}

TEST(ActionMap, SeveralBindingsTheLargestWinsAndRelativeAxesSumPerStep) {
    ActionMap m = make(R"({"axes": [
        {"name": "MoveX", "sensitivity": 10, "bindings": [{"positive": "keyboard.D"}, {"axis": "gamepad.0.axis.left_x"}]},
        {"name": "LookX", "sensitivity": 2, "bindings": [{"axis": "mouse.dx", "scale": 0.01}]}]})");
    m.feed(stick(-0.04f, 0));
    m.feed(keys(key_d));
    m.update(0.001);  // digital: 10/s * 1 ms = 0.01, analog: -0.04 * 10 = -0.4: larger
    EXPECT_NEAR(m.axis("MoveX"), -0.4f, 1e-6f);
    Sample motion;
    motion.stream = 2;
    motion.kind = SampleKind::axes;
    motion.data.axes.count = 2;
    motion.data.axes.value[0] = 5;
    m.feed(motion);
    m.feed(motion);
    m.update(0.01);
    EXPECT_NEAR(m.axis("LookX"), 10 * 0.01f * 2, 1e-6f);  // two deltas of 5 counts
    m.update(0.01);
    EXPECT_EQ(m.axis("LookX"), 0.0f);  // no motion this step
}

TEST(ActionMap, ButtonsFromAnyBindingWithEdges) {
    ActionMap m = make(R"({"buttons": [{"name": "Spray", "bindings": ["gpio.extinguisher.lever", "wiimote.0.button.B", "nunchuk.0.button.Z"]}]})");
    ASSERT_EQ(m.unbound().size(), 1u);
    EXPECT_EQ(m.unbound()[0], "nunchuk.0.button.Z");  // no Nunchuk here: unbound, not an error
    Sample lever;
    lever.stream = 3;
    lever.kind = SampleKind::gpio_event;
    lever.data.gpio = {0, 1};
    m.feed(lever);
    m.update(0.01);
    EXPECT_TRUE(m.button("Spray"));
    EXPECT_TRUE(m.pressed("Spray"));
    m.update(0.01);
    EXPECT_FALSE(m.pressed("Spray"));
    lever.data.gpio.rising = 0;
    m.feed(lever);
    Sample b;
    b.stream = 4;
    b.kind = SampleKind::buttons;
    b.data.buttons = 1u << 2;  // B
    m.feed(b);
    m.update(0.01);
    EXPECT_TRUE(m.button("Spray"));  // the Wii remote still holds it
    b.data.buttons = 1u << 3;  // A only
    m.feed(b);
    m.update(0.01);
    EXPECT_FALSE(m.button("Spray"));
    EXPECT_TRUE(m.released("Spray"));
    EXPECT_FALSE(m.button("NoSuchButton"));
}

TEST(ActionMap, HeadFromTheTrackerOrTheFixedPose) {
    ActionMap m = make(R"({"head": {"channel": "head.0.pose", "position": [0, 1.6, 0.2], "min_confidence": 0.5}})");
    EXPECT_FALSE(m.head().tracked);
    EXPECT_FLOAT_EQ(m.head().position.y, 1.6f);
    Sample p;
    p.stream = 5;
    p.kind = SampleKind::pose;
    p.data.pose = {{0.3f, 1.7f, -0.1f}, {0, 0, 0, 1}, 0.9f};
    m.feed(p);
    EXPECT_TRUE(m.head().tracked);
    EXPECT_FLOAT_EQ(m.head().position.x, 0.3f);
    p.data.pose.position[0] = 9.0f;
    p.data.pose.confidence = 0.2f;  // a dark frame: ignored
    m.feed(p);
    EXPECT_FLOAT_EQ(m.head().position.x, 0.3f);
}

// Two cameras tracking one head: the confidence-weighted mean of the fresh poses that
// agree with the most confident; a camera that stopped reporting drops out after fresh_s;
// one that sees someone else (beyond agree_m) does not pull the head.
TEST(ActionMap, TwoTrackersOfOneHeadAreFused) {
    ActionMap m =
        make(R"({"head": {"channel": "kinect.0.head", "more_channels": ["kinect.1.head"], "min_confidence": 0.1, "agree_m": 0.15, "fresh_s": 0.1}})");
    EXPECT_TRUE(m.unbound().empty());
    auto pose = [](std::uint16_t stream, float x, float confidence) {
        Sample p;
        p.stream = stream;
        p.kind = SampleKind::pose;
        p.data.pose = {{x, 1.7f, 0.0f}, {0, 0, 0, 1}, confidence};
        return p;
    };
    m.feed(pose(7, 0.30f, 0.9f));
    EXPECT_FLOAT_EQ(m.head().position.x, 0.30f);  // alone: as it came
    m.feed(pose(8, 0.40f, 0.3f));
    EXPECT_FLOAT_EQ(m.head().position.x, (0.9f * 0.30f + 0.3f * 0.40f) / 1.2f);
    m.feed(pose(8, 0.90f, 0.5f));  // camera 1 now sees someone else: not pulled
    EXPECT_FLOAT_EQ(m.head().position.x, 0.30f);
    m.feed(pose(8, 0.35f, 0.6f));
    for (int i = 0; i < 12; ++i) m.update(0.01);  // camera 0 goes quiet for 0.12 s...
    m.feed(pose(8, 0.36f, 0.6f));
    EXPECT_FLOAT_EQ(m.head().position.x, 0.36f);  // ...and no longer counts
    EXPECT_TRUE(m.head().tracked);
}

TEST(ActionMap, BadConfigsNameTheFileAndField) {
    const auto fails_with = [](const std::string& json, const std::string& needle) {
        try {
            parse_action_map(parse_json(json, "input.json"));
            ADD_FAILURE() << "accepted " << json;
        } catch (const ConfigError& e) {
            EXPECT_NE(std::string(e.what()).find("input.json"), std::string::npos) << e.what();
            EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
        }
    };
    fails_with(R"({"axes": [{"name": "X", "dead_zone": 1.5, "bindings": []}]})", "/axes/0/dead_zone");
    fails_with(R"({"axes": [{"name": "X", "bindings": [{"negative": "keyboard.A"}]}]})", "/axes/0/bindings/0");
    fails_with(R"({"buttons": [{"name": "Spray", "bindings": ["a"]}, {"name": "Spray", "bindings": []}]})", "twice");
    fails_with(R"({"axis": []})", "axis");
    fails_with(R"({"head": {"channel": "kinect.0.head", "more_channels": "kinect.1.head"}})", "/head/more_channels");
    fails_with(R"({"head": {"channel": "kinect.0.head", "agree_m": 0}})", "/head/agree_m");
}

TEST(ActionMap, TheBundledDefaultMapLoads) {
    const ActionMapConfig c = load_action_map(test::content("input/default.json"));
    EXPECT_GE(c.axes.size(), 4u);
    ActionMap m(c);
    m.bind(streams());
    EXPECT_GE(m.axis_index("MoveX"), 0);
    EXPECT_GE(m.button_index("Spray"), 0);
}

TEST(ActionMap, MouseLookTurnsTheFixedHead) {
    ActionMap m = make(R"({"axes": [{"name": "LookX", "bindings": [{"axis": "mouse.dx", "scale": 0.01}]},
                                    {"name": "LookY", "bindings": [{"axis": "mouse.dy", "scale": 0.01}]}],
        "head": {"look_x": "LookX", "look_y": "LookY"}})");
    Sample motion;
    motion.stream = 2;
    motion.kind = SampleKind::axes;
    motion.data.axes.count = 2;
    motion.data.axes.value[0] = 50;  // 0.5 rad of yaw to the right
    motion.data.axes.value[1] = 500;  // 5 rad of pitch down: held at -85 degrees
    m.feed(motion);
    m.update(0.01);
    const vec3 forward = m.head().orientation * vec3(0, 0, -1);
    EXPECT_FALSE(m.head().tracked);
    EXPECT_NEAR(std::asin(-forward.y), glm::radians(85.0f), 1e-4f);  // looking down, at the limit
    EXPECT_GT(forward.x, 0.0f);  // and to the right
    EXPECT_THROW(parse_action_map(parse_json(R"({"head": {"look_x": "Nope"}})", "x.json")), ConfigError);
}

TEST(ActionMap, AimFromTheRemoteHeldThroughDropoutsElseAlongTheView) {
    ActionMap m = make(R"({"head": {"position": [0, 1.7, 0]}, "aim": {"channel": "wiimote.0.aim", "hold_seconds": 0.1}})");
    m.update(0.01);
    EXPECT_FALSE(m.aim().from_device);  // nothing aimed yet: along the view, from the hip
    EXPECT_NEAR(m.aim().direction.z, -1.0f, 1e-6f);
    EXPECT_NEAR(m.aim().origin.y, 1.2f, 1e-6f);
    Sample a;
    a.stream = 6;
    a.kind = SampleKind::pose;
    const quat left = glm::angleAxis(glm::radians(90.0f), vec3(0, 1, 0));  // local -z turned to -x
    a.data.pose = {{0.2f, 1.1f, 0.0f}, {left.x, left.y, left.z, left.w}, 1.0f};
    m.feed(a);
    m.update(0.01);
    EXPECT_TRUE(m.aim().from_device);
    EXPECT_NEAR(m.aim().direction.x, -1.0f, 1e-5f);
    EXPECT_FLOAT_EQ(m.aim().origin.x, 0.2f);
    a.data.pose.confidence = 0.0f;  // lost: ignored, the last ray is held ...
    m.feed(a);
    for (int i = 0; i < 9; ++i) m.update(0.01);
    EXPECT_TRUE(m.aim().from_device);
    for (int i = 0; i < 3; ++i) m.update(0.01);
    EXPECT_FALSE(m.aim().from_device);  // ... for hold_seconds, then the view takes over
    EXPECT_THROW(parse_action_map(parse_json(R"({"aim": {"hold_seconds": -1}})", "x.json")), ConfigError);
}
