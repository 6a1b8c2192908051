#include "display_views.hpp"

#include <cstdio>

namespace cave {

std::vector<RenderView> to_render_views(const std::vector<DisplayView>& views, std::uint32_t image) {
    std::vector<RenderView> out;
    to_render_views(views, image, out);
    return out;
}

void to_render_views(const std::vector<DisplayView>& views, std::uint32_t image, std::vector<RenderView>& out) {
    out.clear();
    for (const DisplayView& v : views) {
        if (v.image == image) out.push_back(v);
    }
}

HeadPose head_pose(const cli::Args& args, const DisplayConfig& display) {
    HeadPose head;
    head.position = display.default_head;
    if (auto text = args.value("head")) {
        float x = 0, y = 0, z = 0;
        char tail = 0;
        if (std::sscanf(text->c_str(), "%f,%f,%f%c", &x, &y, &z, &tail) != 3) {
            throw cli::UsageError("--head expects X,Y,Z in metres (e.g. 0.3,1.6,-0.2), got '" + *text + "'");
        }
        head.position = vec3(x, y, z);
    }
    const double yaw = args.number_or("yaw", 0.0, -360.0, 360.0);
    head.orientation = glm::angleAxis(glm::radians(static_cast<float>(yaw)), vec3(0, 1, 0));
    return head;
}

RigMode rig_mode(const cli::Args& args) {
    const std::string mode = args.value_or("mode", "tracked");
    if (mode == "tracked") return RigMode::tracked;
    if (mode == "paper") return RigMode::paper;
    throw cli::UsageError("--mode expects paper or tracked, got '" + mode + "'");
}

}  // namespace cave
