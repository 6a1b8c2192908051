#include "cave/options/render_options.hpp"

#include <cstdio>

namespace cave {

std::pair<std::uint32_t, std::uint32_t> parse_size(const std::string& text) {
    unsigned w = 0, h = 0;
    char tail = 0;
    if (std::sscanf(text.c_str(), "%ux%u%c", &w, &h, &tail) != 2 || w == 0 || h == 0 || w > 16384 || h > 16384) {
        throw cli::UsageError("--size expects WIDTHxHEIGHT (1 to 16384 each), got '" + text + "'");
    }
    return {w, h};
}

GpuOptions gpu_options(const cli::Args& args) {
    GpuOptions o;
    o.gpu_name = args.value_or("gpu", "");
    o.validation = args.flag("validation");
    return o;
}

RendererOptions renderer_options(const cli::Args& args) {
    RendererOptions o;
    const std::string name = args.value_or("lighting", "per_pixel");
    const auto lighting = parse_lighting(name);
    if (!lighting) throw cli::UsageError("--lighting expects per_pixel or per_vertex, got '" + name + "'");
    o.lighting = *lighting;
    return o;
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
