#pragma once
// What `cave replay-info` reports about a recording: streams with their counts, measured
// rates, durations and gaps, the metadata and attachments, and any damage found and
// recovered; and the attachments written out.
#include <filesystem>
#include <string>
#include <vector>

#include "cave/core/config.hpp"
#include "cave/record/mcap_reader.hpp"

namespace cave {

Json recording_info(const McapReader& reader);
std::string recording_info_text(const Json& info);
// 0 intact, 2 damage found and the rest recovered, 1 nothing readable.
int recording_exit_status(const McapReader& reader);

}  // namespace cave
