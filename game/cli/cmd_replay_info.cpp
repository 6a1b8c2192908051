#include <iostream>

#include "cave/options/args.hpp"
#include "commands.hpp"
#include "cave/record/attachment_files.hpp"
#include "recording_info.hpp"

namespace cave {

namespace {
constexpr const char* replay_info_usage = R"(usage: cave replay-info FILE.mcap [--json] [--extract DIR]

Prints a recording's streams (messages, measured and nominal rates, durations, sequence
gaps and the longest interval), its metadata, and any damage found. A damaged file --
truncated by a crash, a chunk with a bad CRC -- is read as far as it can be and what was
recovered is reported. Its attachments (the files that made the session: scenario, scene,
display, input map, device configs) are listed; --extract DIR writes them under DIR by
their names, a content folder's layout ("scenarios/kitchen.json").

exit status: 0 intact, 2 damage found and the rest recovered, 1 nothing readable.

options:
  --json         JSON output
  --extract DIR  write the attachments under DIR
  -h, --help     this text
)";
}  // namespace

int cmd_replay_info(const std::vector<std::string>& argv) {
    const cli::Args args(argv, {{"extract"}, {"help", "json"}, 1});
    if (args.flag("help")) {
        std::cout << replay_info_usage;
        return 0;
    }
    if (args.positional().empty()) throw cli::UsageError("a recording FILE.mcap is required");
    const McapReader reader(args.positional()[0]);  // RecordError (exit 1) when it is not MCAP at all
    const Json info = recording_info(reader);
    if (args.flag("json")) std::cout << info.dump(2) << "\n";
    else std::cout << recording_info_text(info);
    if (const auto dir = args.value("extract")) {
        const auto written = extract_attachments(reader, *dir);
        if (!args.flag("json"))
            std::cout << "  " << written.size() << " attachment" << (written.size() == 1 ? "" : "s") << " written under " << *dir << "\n";
    }
    return recording_exit_status(reader);
}

}  // namespace cave
