#pragma once
// The files that made a session, kept in its recording as MCAP attachments: the scenario,
// scene, display and input map a run names, and the configs of the devices recorded
// (content/devices/*.json). Each is named by its path under the content folder
// ("scenarios/kitchen.json"; a file elsewhere by its file name), so `cave replay-info
// --extract DIR` gives a content folder's layout back.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "cave/hal/device_hub.hpp"

namespace cave {

using AttachSink = std::function<void(const std::string& name, const std::string& media_type, std::span<const std::uint8_t> data)>;

// `files`, then the recorded devices' configs found under `content`, each once; a file that
// is not there (a device running on its defaults) is left out.
void attach_session_files(const std::vector<HubStream>& streams, const std::vector<std::filesystem::path>& files,
                          const std::filesystem::path& content, const AttachSink& attach);

}  // namespace cave
