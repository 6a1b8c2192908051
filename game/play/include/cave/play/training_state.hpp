#pragma once
// The training game's state as the instructor's console shows it (GET /api/state): the
// keys are fixed, other tools read them --
//   {"scenario", "title", "stage", "time_s", "paused", "outcome",
//    "pass": {"pull", "aim", "squeeze", "sweep"}, "fire": {"intensity", "burning"},
//    "extinguisher": {"agent_left_kg", "pin_pulled", "failed", "lever", "capacity_kg", "holding"},
//    "head": [x, y, z], "position", "yaw", "cave_aim": {"origin", "direction"},
//    "events": [{"time_s", "kind", "text"}], "score"}
// null for what has not happened (a PASS step not done, the outcome before the end, an
// untracked head). time_s is the scenario's clock: it stands still while paused.
// And its floor plans (GET /api/plan): the building's walls and the CAVE's, seen from above.
#include <cstddef>

#include "cave/core/config.hpp"
#include "cave/display/display_config.hpp"

namespace cave {

class TrainingGame;

struct TrainingStateOptions {
    std::size_t max_events = 50;  // the latest ones (the event stream carries every one)
    // "fire_history": [[t, intensity], ...] from the game's samples, every n-th so that at
    // most this many (a page that joins late draws the whole fire); 0: none.
    std::size_t fire_history_points = 150;
};

Json training_state_json(const TrainingGame& game, const TrainingStateOptions& options = {});
// One event as the console's log and its event stream carry it.
Json training_event_json(double time_s, const std::string& kind, const std::string& text);
// {"building": {"bounds": [x0, z0, x1, z1], "boxes": [[x0, z0, x1, z1], ...], "fire": [x, z]},
//  "cave": {"walls": [{"name", "a": [x, z], "b": [x, z]}], "half_extent"}}
Json training_plan_json(const TrainingGame& game, const DisplayConfig* display);

}  // namespace cave
