#pragma once
// A window's cursor, buttons and held keys for an interface drawn over it (the game's HUD
// and menus, the desktop's start menu), polled: the window's callbacks belong to the
// keyboard and mouse devices, which record what the game is given.
#include "cave/ui/ui_context.hpp"

struct GLFWwindow;

namespace cave {

UiInput poll_ui_input(GLFWwindow* window);

}  // namespace cave
