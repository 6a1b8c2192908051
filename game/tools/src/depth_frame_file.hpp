#pragma once
// What cave depth-head and cave depth-skeleton share: a raw depth frame read from a file
// and decoded to millimetres, and the camera's intrinsics from --intrinsics or --lens.
#include <cstdint>
#include <string>
#include <vector>

#include "cave/depth/pixel_formats.hpp"
#include "cave/hal/depth_frame_pool.hpp"
#include "cave/options/args.hpp"

namespace cave {

// --frame FILE (required), --size WxH (640x480), --format F (u16mm), --units-mm U (1):
// UsageError for a bad or missing one.
struct DepthFrameArgs {
    std::string path;
    std::uint32_t width = 640, height = 480;
    DepthPixelFormat format = DepthPixelFormat::u16mm;
    DepthDecodeOptions decode;
};
DepthFrameArgs parse_depth_frame_args(const cli::Args& args);

// --lens FILE, else --intrinsics fx,fy,cx,cy, else the Kinect v1's nominal depth camera
// (525, 525, centre) scaled to the size. UsageError for bad values.
DepthIntrinsics parse_depth_intrinsics(const cli::Args& args, std::uint32_t width, std::uint32_t height);
// The frame's bytes decoded; std::runtime_error naming the file when it cannot be.
std::vector<std::uint16_t> decode_depth_file(const std::string& path, DepthPixelFormat format, std::uint32_t width, std::uint32_t height,
                                             const DepthDecodeOptions& options);

}  // namespace cave
