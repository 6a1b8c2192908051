#pragma once
// `cave run --console [ADDR:]PORT`: the instructor's live console for a scenario session
// (game/console). The planner binds the console's actions to the game's instructor buttons
// (the F-keys' twins), adds the console's device to the session's input (so an action is
// recorded and replayed like a key), and has the game publish its state after each step --
// at most every 100 ms, and at once when an event happened or an action was taken in --
// through a channel the server reads without the session ever waiting on it.
#include <memory>
#include <optional>
#include <string>

#include "cave/console/console_channel.hpp"
#include "cave/console/console_server.hpp"
#include "cave/input/action_map.hpp"
#include "cave/run/run_options.hpp"

namespace cave {

struct RunPlan;
class StatePublisher;

struct ConsolePlan {
    ConsoleSettings settings;
    std::shared_ptr<ConsoleChannel> channel;
    std::shared_ptr<StatePublisher> publisher;  // the game's observer
};

// The console's actions as action-map bindings: console.0.pause -> InstructorHold, ...
// (a replayed recording with a console.0 stream gets them too).
void add_console_bindings(ActionMapConfig& actions);

// A live session in a window: the pause menu's buttons send console actions through the
// console.0 device (the console's own channel with --console, else one of its own), so
// they are recorded and replayed like the instructor's.
void plan_pause_menu(const RunOptions& o, RunPlan& plan);

// Sets the console up in the plan (its channel, the device, the game's observer); none
// without --console or on a render node. Throws cli::UsageError for a --console without a
// scenario.
std::optional<ConsolePlan> plan_console(const RunOptions& options, RunPlan& plan);

// Starts the server (std::runtime_error when it cannot bind) for the planned console.
std::unique_ptr<ConsoleServer> start_console(const RunPlan& plan);

// After the session: the final state published, the channel closed (open pages see the end).
void end_console(const RunPlan& plan);

}  // namespace cave
