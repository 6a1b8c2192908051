#pragma once
// Display rigs (engine/display) -> the renderer's views, and the options the programs share.
#include <optional>
#include <string>
#include <vector>

#include "cave/display/rig.hpp"
#include "cave/render/render_view.hpp"
#include "cli.hpp"

namespace cave {

// The views of one output image (stereo pairs make two).
std::vector<RenderView> to_render_views(const std::vector<DisplayView>& views, std::uint32_t image);
void to_render_views(const std::vector<DisplayView>& views, std::uint32_t image, std::vector<RenderView>& out);  // reuses out

// --head X,Y,Z (default: the display's default head) and --yaw DEG.
HeadPose head_pose(const cli::Args& args, const DisplayConfig& display);
// --mode paper|tracked (default tracked).
RigMode rig_mode(const cli::Args& args);

}  // namespace cave
