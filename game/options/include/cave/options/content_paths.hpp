#pragma once
#include <filesystem>
#include <optional>
#include <string>

namespace cave {

// Where the bundled content/ folder is: --content, else $CAVE_CONTENT, else next to the
// program (build/bin/../../content), else the source tree the program was built from.
std::filesystem::path find_content_dir(const std::optional<std::string>& override_dir);

}  // namespace cave
