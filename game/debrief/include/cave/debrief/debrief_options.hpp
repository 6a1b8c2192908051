#pragma once
// What a debrief replays and how: the recording, the content it needs, the frames' size
// and rate (the defaults are `cave run --replay`'s, so the frames are the ones it writes),
// and how often the replay keeps a snapshot of the simulation.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace cave::debrief {

struct DebriefOptions {
    std::filesystem::path recording;
    std::optional<std::string> content;  // the content folder (default: found next to the program)
    std::optional<std::pair<std::uint32_t, std::uint32_t>> size;  // --size, as cave run takes it
    double fps = 30;  // cave run's default
    double snapshot_every_s = 5;  // session time between snapshots (further apart past 120)
    std::filesystem::path program = "/proc/self/exe";  // the cave program that runs the replay
};

// The replay process's command line: `cave debrief --replay-worker FD FILE [--content DIR]
// [--size WxH] [--fps F] [--snapshot-every S]` (its link to the server is FD).
std::vector<std::string> replay_worker_command(const DebriefOptions& options, int fd);

}  // namespace cave::debrief
