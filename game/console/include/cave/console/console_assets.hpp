#pragma once
// The console's page, embedded in the program at build time (game/console/web: its HTML,
// CSS and JavaScript; no CDN, nothing read from disk at run time). These are the only files
// the console serves, by exact path.
#include <string>
#include <string_view>
#include <vector>

namespace cave {

struct ConsoleAsset {
    std::string_view bytes;
    const char* content_type;
};

// "/" (the console), "/records" (a trainee's history), "/console.js", "/console.css"; none
// for any other path.
const ConsoleAsset* console_asset(const std::string& path);
const std::vector<std::string>& console_asset_paths();

}  // namespace cave
