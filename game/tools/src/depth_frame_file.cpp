#include "depth_frame_file.hpp"

#include <fstream>
#include <iterator>
#include <stdexcept>
#include <tuple>

#include "cave/hal/lens_model.hpp"
#include "cave/options/render_options.hpp"

namespace cave {

namespace {
std::vector<std::uint8_t> read_bytes(const std::string& path) {
    std::ifstream f(path, std::ios::binary);
    if (!f) throw std::runtime_error(path + ": cannot read");
    return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

}  // namespace

DepthFrameArgs parse_depth_frame_args(const cli::Args& args) {
    DepthFrameArgs f;
    const auto path = args.value("frame");
    if (!path) throw cli::UsageError("--frame FILE is required");
    f.path = *path;
    std::tie(f.width, f.height) = parse_size(args.value_or("size", "640x480"));
    const std::string format_name = args.value_or("format", "u16mm");
    const auto format = parse_depth_pixel_format(format_name);
    if (!format) throw cli::UsageError("--format expects one of " + depth_pixel_format_names() + ", got '" + format_name + "'");
    f.format = *format;
    f.decode.units_mm = args.number_or("units-mm", 1.0, 1e-6, 1e6);
    return f;
}

DepthIntrinsics parse_depth_intrinsics(const cli::Args& args, std::uint32_t width, std::uint32_t height) {
    if (auto lens = args.value("lens")) {
        if (args.value("intrinsics")) throw cli::UsageError("--lens and --intrinsics both give the intrinsics: pick one");
        return load_lens_model(*lens);  // ConfigError naming the file: exit 1
    }
    const auto list = args.number_list("intrinsics", -1e6, 1e6);
    if (!list) {
        const float sx = static_cast<float>(width) / 640.0f, sy = static_cast<float>(height) / 480.0f;
        return DepthIntrinsics{525.0f * sx, 525.0f * sy, (static_cast<float>(width) - 1.0f) * 0.5f, (static_cast<float>(height) - 1.0f) * 0.5f};
    }
    if (list->size() != 4) throw cli::UsageError("--intrinsics expects 4 numbers fx,fy,cx,cy, got " + std::to_string(list->size()));
    if (!((*list)[0] > 0) || !((*list)[1] > 0)) throw cli::UsageError("--intrinsics: fx and fy must be positive");
    return DepthIntrinsics{static_cast<float>((*list)[0]), static_cast<float>((*list)[1]), static_cast<float>((*list)[2]),
                           static_cast<float>((*list)[3])};
}

std::vector<std::uint16_t> decode_depth_file(const std::string& path, DepthPixelFormat format, std::uint32_t w, std::uint32_t h,
                                             const DepthDecodeOptions& options) {
    const std::vector<std::uint8_t> bytes = read_bytes(path);
    std::vector<std::uint16_t> mm(static_cast<std::size_t>(w) * h);
    const DepthDecodeResult r = decode_depth(format, bytes, w, h, mm, options);
    if (!r.ok) throw std::runtime_error(path + ": " + r.error);
    return mm;
}

}  // namespace cave
