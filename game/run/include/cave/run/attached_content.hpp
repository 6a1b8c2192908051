#pragma once
// `cave run --replay F --from-attachments`: the session replayed with the files it was
// recorded with -- its scenario, scene, input map, display and device configs, as the
// recording attached them -- when the content folder has changed since. The attachments
// are written into a folder of their own (under the run's --out), and everything else of
// the content folder (prefabs, other scenarios, sounds) is linked in beside them, so the
// replay reads one content folder as usual.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "cave/record/mcap_reader.hpp"

namespace cave {

struct AttachedContent {
    std::filesystem::path dir;  // the content folder the replay reads
    std::vector<std::string> files;  // the attachments there, by name ("scenarios/kitchen.json")
    // The attached file for a path the recording's metadata names (its scene, its display,
    // absolute paths on the recording machine): the attachment whose name ends that path.
    std::optional<std::filesystem::path> find(const std::filesystem::path& recorded) const;
};

// Throws RecordError naming the recording when it has no attachments, or `dir` when it
// cannot be written. `dir` is made anew.
AttachedContent attached_content(const McapReader& recording, const std::filesystem::path& content, const std::filesystem::path& dir);

}  // namespace cave
