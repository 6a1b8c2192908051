// Instructions that name the player's own inputs: {Action} filled from the shipped action
// map (content/input/default.json) for the device in use, and the device in use followed
// from what the player presses.
#include <gtest/gtest.h>

#include "cave/input/binding_names.hpp"
#include "test_paths.hpp"

using namespace cave;

namespace {

ActionMapConfig shipped() { return load_action_map(test::content("input/default.json")); }

std::vector<HubStream> desktop_with_gamepad() {
    std::vector<HubStream> s;
    s.push_back({"keyboard", 0, {"keys", SampleKind::buttons, 0, "", {"E", "W", "S", "A", "D", "Space", "P"}, "-"}});
    s.push_back({"gamepad.0", 1, {"button", SampleKind::buttons, 0, "", {"a", "b", "x", "y"}, "button"}});
    s.push_back({"gamepad.0", 2, {"axis", SampleKind::axes, 0, "", {"left_x", "left_y"}, "axis"}});
    return s;
}

Sample buttons(std::uint16_t stream, std::uint32_t mask) {
    Sample s;
    s.stream = stream;
    s.kind = SampleKind::buttons;
    s.data.buttons = mask;
    return s;
}

}  // namespace

TEST(BindingNames, ChannelsReadAsAPlayerNamesThem) {
    EXPECT_EQ(channel_display_name("keyboard.E"), "E");
    EXPECT_EQ(channel_display_name("keyboard.Space"), "Space");
    EXPECT_EQ(channel_display_name("mouse.left"), "the left mouse button");
    EXPECT_EQ(channel_display_name("gamepad.0.button.a"), "A");
    EXPECT_EQ(channel_display_name("gamepad.0.button.right_trigger"), "RT");
    EXPECT_EQ(channel_display_name("gamepad.0.axis.left_y"), "the left stick");
    EXPECT_EQ(channel_display_name("wiimote.0.button.1"), "button 1");
    EXPECT_EQ(channel_display_name("wiimote.0.button.B"), "B");
    EXPECT_EQ(channel_display_name("wiimote.0.nunchuk.C"), "C");
    EXPECT_EQ(channel_display_name("wiimote.0.stick.x"), "the Nunchuk stick");
    EXPECT_EQ(channel_display_name("gpio.extinguisher.lever"), "the extinguisher's lever");
    EXPECT_EQ(channel_device("gpio.extinguisher.lever"), "gpio.extinguisher");
    EXPECT_EQ(channel_device("wiimote.0.button.1"), "wiimote.0");
    EXPECT_EQ(channel_device("keyboard.E"), "keyboard");
}

TEST(BindingNames, TheShippedMapNamesEachDevicesOwnInput) {
    const ActionMapConfig map = shipped();
    const std::string text = "Open the door ({Interact}) and find it.";
    EXPECT_EQ(fill_action_names(text, map, "keyboard"), "Open the door (E) and find it.");
    EXPECT_EQ(fill_action_names(text, map, "gamepad.0"), "Open the door (A) and find it.");
    EXPECT_EQ(fill_action_names(text, map, "wiimote.0"), "Open the door (button 1) and find it.");
    EXPECT_EQ(fill_action_names("{MoveY}", map, "keyboard"), "W / S");
    EXPECT_EQ(fill_action_names("{Spray}", map, "mouse"), "the left mouse button");
    EXPECT_EQ(fill_action_names("{Spray}", map, "gpio.extinguisher"), "the extinguisher's lever");
    EXPECT_EQ(fill_action_names("{LadderExtend}, {LadderRetract}", map, "wiimote.0"), "C, Z");
}

TEST(BindingNames, UnknownActionsStayVisibleAndAreListed) {
    const ActionMapConfig map = shipped();
    EXPECT_EQ(fill_action_names("press {Jump} or {Interact}", map, "keyboard"), "press {Jump} or E");
    EXPECT_EQ(fill_action_names("a brace { left open", map, "keyboard"), "a brace { left open");
    EXPECT_EQ(unknown_action_names("{Jump} {Interact} {Jump} {Fly}", map), (std::vector<std::string>{"Jump", "Fly"}));
}

TEST(BindingNames, TheDeviceInUseIsTheLastOnePressed) {
    ActionMap actions(shipped());
    actions.bind(desktop_with_gamepad());
    EXPECT_EQ(actions.input_device(), "keyboard") << "nothing pressed: the keyboard before a gamepad";
    EXPECT_TRUE(actions.is_bound("keyboard.E"));
    EXPECT_FALSE(actions.is_bound("wiimote.0.button.1"));
    actions.feed(buttons(1, 1));  // gamepad A
    actions.update(0.02);
    EXPECT_EQ(actions.input_device(), "gamepad.0");
    EXPECT_EQ(fill_action_names("({Interact})", actions.config(), actions.input_device(), &actions), "(A)");
    actions.feed(buttons(1, 0));
    actions.feed(buttons(0, 1));  // keyboard E
    actions.update(0.02);
    EXPECT_EQ(actions.input_device(), "keyboard");
    // A device without its own binding of the action: the first binding the session has.
    EXPECT_EQ(action_binding_name(actions.config(), "Interact", "mouse", &actions), "E");
}

TEST(BindingNames, EveryShippedScenarioNamesOnlyActionsTheMapHas) {
    const ActionMapConfig map = shipped();
    std::size_t named = 0;
    for (const auto& entry : std::filesystem::directory_iterator(test::content("scenarios"))) {
        const JsonDocument doc = load_json_file(entry.path());
        if (!doc.root.contains("instructions")) continue;
        for (const auto& [stage, text] : doc.root["instructions"].items()) {
            const std::string t = text.get<std::string>();
            EXPECT_EQ(unknown_action_names(t, map), std::vector<std::string>{}) << entry.path() << ": " << stage;
            named += t.find('{') != std::string::npos;
        }
    }
    EXPECT_GE(named, 10u) << "the scenarios write their inputs as {Action}";
}
