#pragma once
// A desktop player's settings in `cave run` (desktop_settings.hpp): a live session in a
// window binds the player's keys and mouse over the action map, draws the desktop display
// with their field of view, full screen if they asked, at their volume; its recording keeps
// the input settings (metadata "input_settings"), and a replay of it binds as it did.
#include "cave/run/run_plan.hpp"

namespace cave {

// Before the action map is bound: the user's settings read (a bad file: a warning on
// stderr, defaults) and applied to `actions` for a live window session; a replay's
// recorded settings applied for a replay.
void plan_desktop_input(const RunOptions& o, RunPlan& plan, ActionMapConfig& actions);
// After the render settings: the field of view, full screen, the volume, and the pause
// menu's settings page (the game edits and saves them).
void plan_desktop_display(const RunOptions& o, RunPlan& plan);

// The one screen of a desktop display widened or narrowed about its centre to `fov_deg`
// horizontally (the eye at `head`), the aspect kept.
DisplayConfig with_horizontal_fov(DisplayConfig display, vec3 head, float fov_deg);

}  // namespace cave
