#pragma once
// Raw 640x480 16-bit depth frames from a folder (the Skeltrack files in shared/data), for
// the benchmarks that replay real frames.
#include <cstdint>
#include <filesystem>
#include <vector>

namespace cave {

// Every 614,400-byte file in `dir`, in name order, as millimetres. Throws
// std::runtime_error naming the folder when there is none (or a file cannot be read).
std::vector<std::vector<std::uint16_t>> load_depth_frames(const std::filesystem::path& dir);

}  // namespace cave
