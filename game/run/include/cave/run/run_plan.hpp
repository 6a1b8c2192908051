#pragma once
// `cave run`'s second step: from the parsed options to the session's configuration. The
// planner reads each file once -- the replayed recording's metadata, the display, the
// action map, the devices' configs, the scenario -- decides the head source once, and
// yields one SessionConfig with one input source (replay, simulated, live or resume). What
// the simulation gets from the display (the seated head of a desktop, whether the held
// extinguisher is drawn) does not depend on whether the session is rendered, so the state
// hash does not either.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "cave/display/display_config.hpp"
#include "cave/input/action_map.hpp"
#include "cave/run/attached_content.hpp"
#include "cave/record/session_recorder.hpp"
#include "cave/run/run_console.hpp"
#include "cave/run/run_options.hpp"
#include "cave/run/run_records.hpp"
#include "cave/run/training_setup.hpp"
#include "cave/session/session_config.hpp"

namespace cave {

class MpiLink;
struct DesktopSettings;

// The display a run shows, resolved once: --display, else the replayed recording's, else
// a scenario's default.
struct ResolvedDisplay {
    std::filesystem::path file;  // absolute
    DisplayConfig config;  // as the file says (the render settings hold it scaled to --size)
    std::string hash;  // of the file's bytes, for a recording's metadata
};

struct RunPlan {
    std::filesystem::path content;
    std::filesystem::path out_dir;
    SessionConfig session;
    std::optional<ResolvedDisplay> display;
    std::shared_ptr<const McapReader> replay;  // the replayed recording, if any
    SessionMetadata recorded;  // its metadata (empty without --replay)
    std::string head_source = "recorded";  // recorded, kinect, dtrack, natnet, vrpn or fixed
    std::optional<TrainingSetup> training;  // a training scenario's game, bot and name
    std::vector<std::uint32_t> screen_rank;  // on a cluster: per display screen, the rank that draws it
    bool render_node = false;  // a cluster rank besides the master: draws, writes nothing else
    std::string trainee;  // the pseudonym (--trainee, else a replay's), "" when none is known
    std::optional<RecordsPlan> records;  // where the session's training record goes, if anywhere
    std::optional<ConsolePlan> console;  // the instructor's live console (--console)
    std::optional<AttachedContent> attached;  // --from-attachments: the recording's files, as `content`
    // A desktop player's settings (run_desktop.hpp): what a live window session uses and its
    // settings page edits, the action map they were applied over, and the input part as the
    // recording's metadata keeps it ("" without).
    std::shared_ptr<DesktopSettings> desktop;
    ActionMapConfig desktop_base_actions;
    std::string input_settings;
    // The scenario's predicted effects, as the session runs them (run_prediction.hpp):
    // "on" or "off" ("" when the scenario marks none); kept in the recording's metadata.
    std::string prediction;
    // Called once the session's recording is closed (report attached), before the training
    // record takes its hash: cave run --record-foxglove adds the Foxglove channels there.
    std::function<void(const std::filesystem::path& recording)> after_recording_closed;
};

// Throws cli::UsageError for options the files make impossible, ConfigError naming a bad
// file and field, RecordError for a file that is not a recording. Prints warnings (a
// damaged recording, a recorded scene that is not here) to stderr.
RunPlan plan_run(const RunOptions& options, MpiLink* link = nullptr);

}  // namespace cave
