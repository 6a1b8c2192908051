#pragma once
// The session report: DIR/report.json (what other tools read: the keys are fixed) and
// DIR/report.html, self-contained (plots as inline SVG, key frames as embedded PNG): the
// aim's trajectory across the fire, the fire's intensity and the agent left over time,
// the PASS steps and events, a few frames cut into the CAVE's walls.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "cave/core/config.hpp"
#include "cave/display/display_config.hpp"

namespace cave {

class TrainingGame;

struct ReportContext {
    std::uint64_t seed = 0;
    std::uint64_t frames = 0;  // presentation frames run
    std::uint64_t state_hash = 0;
    std::string trainee, recording, display;
    double fps = 30;
    std::uint32_t every = 1;  // frame_N.png is presentation frame N * every
    std::filesystem::path frames_dir;  // where frame_N.png were written (empty: none)
    std::optional<DisplayConfig> display_config;  // to cut the frames into walls
};

Json training_report_json(const TrainingGame& game, const ReportContext& context);
// Writes report.json and report.html into `dir` and returns report.json's JSON; throws
// std::runtime_error naming a file it cannot write.
Json write_training_report(const std::filesystem::path& dir, const TrainingGame& game, const ReportContext& context);

}  // namespace cave
