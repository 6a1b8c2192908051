#pragma once
// A recording's attachments (the files that made its session) as files again: for
// `cave replay-info --extract DIR`, and for `cave run --replay F --from-attachments`, which
// replays with them in place of the content folder's own.
#include <filesystem>
#include <string>
#include <vector>

#include "cave/record/mcap_reader.hpp"

namespace cave {

// Where an attachment named `name` (a path in a content folder: "scenarios/kitchen.json")
// goes under `dir`: only its plain components ("..", "." and a root dropped), each kept to
// characters a file name may safely hold -- never outside `dir`, whatever the file says.
std::filesystem::path attachment_path(const std::filesystem::path& dir, const std::string& name);

// Every attachment written under `dir` at its attachment_path; a second of one name (a
// merge of two sessions' files) gets -2, a third -3. Returns the files written;
// RecordError names one that cannot be.
std::vector<std::filesystem::path> extract_attachments(const McapReader& reader, const std::filesystem::path& dir);

}  // namespace cave
