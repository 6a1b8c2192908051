#pragma once
// `cave export FILE.mcap --foxglove OUT.mcap` (docs/devices.md): a recording as Foxglove
// opens it. The device streams go over as they are (record/foxglove.hpp); a training
// session's recording is also replayed, as `cave run --replay` would, and what the game
// made of the input is written beside them, at the recorded times:
//   /game/events   foxglove.Log: the session's events (stages, PASS steps, the instructor's
//                  actions, warnings such as a squeeze before the pin)
//   /game/state    every fixed step: fire intensity, burning cells, heat release, agent
//                  left, discharging, the stage, the trainee's place
//   /game/crowd    every fixed step of an evacuation: the crowd's moods, fear, people out
//   /tf            foxglove.FrameTransforms: world <- cave (the rig moving through the
//                  building) every step, and each depth camera's mount in the cave
// The export is deterministic: the same recording and content give the same bytes.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

#include "cave/record/mcap.hpp"

namespace cave {

struct FoxgloveExportOptions {
    std::filesystem::path recording, out;
    Compression compression = Compression::zstd;
    std::optional<std::string> content;  // the content folder (default: found next to the program)
    bool game = true;  // replay a training session for its game channels
    bool copy_records = true;  // the recording's metadata records and attachments too
};

struct FoxgloveExportResult {
    std::uint64_t device_channels = 0, device_messages = 0, undecodable = 0;
    std::uint64_t game_messages = 0;  // events, state, crowd and transforms
    std::string scenario;  // the replayed scenario; empty: none was (not a training recording)
    std::uint64_t replay_state_hash = 0;  // the replay's state hash (cave run's)
};

// Throws RecordError naming a file that is not a recording or cannot be written,
// ConfigError naming a bad content file. `out` must not be the recording.
FoxgloveExportResult export_foxglove(const FoxgloveExportOptions& options);

// `cave run --record F --record-foxglove`: the Foxglove channels added to the recording
// itself, beside its raw ones (merged in log-time order; a replay reads only the raw
// ones, which keep their step log). The file is replaced when the new one is whole.
FoxgloveExportResult add_foxglove_channels(const std::filesystem::path& recording, const std::optional<std::string>& content);

}  // namespace cave
