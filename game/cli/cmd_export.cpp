// `cave export FILE.mcap --foxglove OUT.mcap`: a recording as Foxglove (and any reader of
// MCAP's JSON channels) shows it, with what the game made of it (game/export).
#include <cstdio>
#include <iostream>

#include "cave/core/config.hpp"
#include "cave/core/hash.hpp"

#include "cave/export/foxglove_session.hpp"
#include "cave/options/args.hpp"
#include "commands.hpp"

namespace cave {

namespace {

constexpr const char* export_usage =
    R"(usage: cave export FILE.mcap --foxglove OUT.mcap [--compression zstd|lz4|none] [--no-game] [--content DIR] [--json]

Writes a second MCAP file that Foxglove opens (docs/devices.md, "Opening a session in
Foxglove"): every device stream in Foxglove's schemas, JSON-encoded -- poses as
foxglove.PoseInFrame in the frame "cave", depth frames as foxglove.RawImage (16UC1,
millimetres), buttons, axes, IR dots, GPIO edges and HID reports as JSON with schemas of
their own -- at their recorded log and publish times, with the recording's metadata and
attachments. A training session's recording is also replayed (as cave run --replay does)
for the game's channels: /game/events (foxglove.Log), /game/state and /game/crowd every
fixed step, /tf (foxglove.FrameTransforms: world <- cave, the depth cameras' mounts).
The same recording and content give the same bytes. The recording is not changed.

exit status: 0 written, 1 bad input (named in the message), 2 usage error.

options:
  --foxglove OUT      the file to write
  --compression C     zstd (default), lz4 or none
  --no-game           the device streams only (no replay)
  --content DIR       the content folder the replay reads (default: found next to the program)
  --json              print what was written as JSON
  -h, --help          this text
)";

}  // namespace

int cmd_export(const std::vector<std::string>& argv) {
    const cli::Args args(argv, {{"foxglove", "compression", "content"}, {"help", "no-game", "json"}, 1});
    if (args.flag("help")) {
        std::cout << export_usage;
        return 0;
    }
    const auto& p = args.positional();
    if (p.size() != 1) throw cli::UsageError("cave export needs one recording (cave export FILE.mcap --foxglove OUT.mcap)");
    const auto out = args.value("foxglove");
    if (!out || out->empty()) throw cli::UsageError("cave export needs --foxglove OUT.mcap (the only export there is)");
    FoxgloveExportOptions o;
    o.recording = p[0];
    o.out = *out;
    const std::string c = args.value_or("compression", "zstd");
    const auto compression = compression_named(c);
    if (!compression) throw cli::UsageError("--compression expects zstd, lz4 or none, got '" + c + "'");
    o.compression = *compression;
    o.content = args.value("content");
    o.game = !args.flag("no-game");
    const FoxgloveExportResult r = export_foxglove(o);
    if (args.flag("json")) {
        Json j{{"out", o.out.string()},        {"device_channels", r.device_channels}, {"device_messages", r.device_messages},
               {"undecodable", r.undecodable}, {"game_messages", r.game_messages},     {"scenario", r.scenario}};
        if (!r.scenario.empty()) j["replay_state_hash"] = hex64(r.replay_state_hash).substr(2);  // as cave run's state-hash: line
        std::cout << j.dump(2) << "\n";
        return 0;
    }
    std::cout << o.out.string() << ": " << r.device_channels << " device streams, " << r.device_messages << " messages";
    if (r.undecodable > 0) std::cout << " (" << r.undecodable << " undecodable samples left out)";
    if (!r.scenario.empty()) std::cout << "; scenario " << r.scenario << " replayed: " << r.game_messages << " game messages";
    else if (r.game_messages > 0) std::cout << "; " << r.game_messages << " transforms";
    std::cout << "\n";
    return 0;
}

}  // namespace cave
