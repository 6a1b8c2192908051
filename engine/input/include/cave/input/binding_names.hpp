#pragma once
// Bindings as a player reads them, so that instructions name the player's own inputs:
// "Open the door ({Interact})" reads "Open the door (E)" at a keyboard, "(A)" with a
// gamepad and "(button 1)" with the Wii remote on the extinguisher.
#include <string>
#include <string_view>
#include <vector>

#include "cave/input/action_map.hpp"

namespace cave {

// The device a channel belongs to: "keyboard.E" -> "keyboard", "wiimote.0.button.1" ->
// "wiimote.0", "gamepad.0.axis.left_x" -> "gamepad.0", "gpio.extinguisher.lever" ->
// "gpio.extinguisher", "mouse.left" -> "mouse".
std::string channel_device(std::string_view channel);

// A channel's name for a player: "keyboard.Space" -> "Space", "mouse.left" -> "the left
// mouse button", "gamepad.0.button.right_trigger" -> "RT", "wiimote.0.button.1" ->
// "button 1", "wiimote.0.nunchuk.C" -> "C", "wiimote.0.stick.y" -> "the Nunchuk stick",
// "gpio.extinguisher.lever" -> "the extinguisher's lever". Unknown channels read as their last part.
std::string channel_display_name(std::string_view channel);

// How `device` works the action `name` (a button or an axis of `map`): its first binding on
// that device ("W / S" for a digital axis), else its first on the keyboard for the mouse
// (and the other way round), else the first binding `bound` has resolved, else the first. Empty when the map has no such action.
std::string action_binding_name(const ActionMapConfig& map, std::string_view name, std::string_view device, const ActionMap* bound = nullptr);

// `text` with every {Action} replaced by action_binding_name; an unknown action's braces
// are kept as they are ("{Nonsense}"), so a typo shows on screen rather than vanishing.
std::string fill_action_names(std::string_view text, const ActionMapConfig& map, std::string_view device, const ActionMap* bound = nullptr);

// The {Action} names `text` uses that `map` has no button or axis for (a scenario's check).
std::vector<std::string> unknown_action_names(std::string_view text, const ActionMapConfig& map);

}  // namespace cave
