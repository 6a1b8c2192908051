#include "cave/bench/depth_files.hpp"

#include <algorithm>
#include <cstdio>
#include <stdexcept>

namespace cave {

std::vector<std::vector<std::uint16_t>> load_depth_frames(const std::filesystem::path& dir) {
    std::vector<std::filesystem::path> files;
    if (!std::filesystem::is_directory(dir)) throw std::runtime_error(dir.string() + ": not a folder of depth frames");
    for (const auto& e : std::filesystem::directory_iterator(dir))
        if (e.is_regular_file() && e.file_size() == 640u * 480u * 2u) files.push_back(e.path());
    std::sort(files.begin(), files.end());
    std::vector<std::vector<std::uint16_t>> frames;
    for (const auto& f : files) {
        std::vector<std::uint16_t> frame(640u * 480u);
        std::FILE* in = std::fopen(f.c_str(), "rb");
        const bool read = in && std::fread(frame.data(), 2, frame.size(), in) == frame.size();
        if (in) std::fclose(in);
        if (!read) throw std::runtime_error(f.string() + ": cannot read");
        frames.push_back(std::move(frame));
    }
    if (frames.empty()) throw std::runtime_error(dir.string() + ": no 640x480 16-bit depth frames (614400-byte files)");
    return frames;
}

}  // namespace cave
