#include "cave/options/content_paths.hpp"

#include <cstdlib>
#include <system_error>

namespace cave {

std::filesystem::path find_content_dir(const std::optional<std::string>& override_dir) {
    if (override_dir) return *override_dir;
    if (const char* env = std::getenv("CAVE_CONTENT"); env && *env) return env;
    std::error_code ec;
    const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
    if (!ec) {
        const auto beside = exe.parent_path().parent_path().parent_path() / "content";
        if (std::filesystem::is_directory(beside, ec)) return beside;
    }
    return CAVE_SOURCE_CONTENT_DIR;
}

}  // namespace cave
