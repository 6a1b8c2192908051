#include "render_options.hpp"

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

}  // namespace cave
