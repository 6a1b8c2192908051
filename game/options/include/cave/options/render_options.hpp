#pragma once
// Options the rendering subcommands share.
#include <cstdint>
#include <string>
#include <utility>

#include "cave/display/rig.hpp"
#include "cave/render/context.hpp"
#include "cave/render/renderer.hpp"
#include "cave/options/args.hpp"

namespace cave {

// "WxH" -> (W, H); UsageError names --size on bad input.
std::pair<std::uint32_t, std::uint32_t> parse_size(const std::string& text);

// --gpu and --validation.
GpuOptions gpu_options(const cli::Args& args);

// --lighting per_pixel|per_vertex.
RendererOptions renderer_options(const cli::Args& args);

// --head X,Y,Z (default: the display's default head) and --yaw DEG.
HeadPose head_pose(const cli::Args& args, const DisplayConfig& display);
// --mode paper|tracked (default tracked).
RigMode rig_mode(const cli::Args& args);

}  // namespace cave
