#include "cave/hal/sample.hpp"

#include <cstring>

namespace cave {

namespace {
constexpr const char* kind_names[sample_kind_count] = {"buttons", "axes", "vec3", "ir_dots", "pose", "depth_frame", "gpio_event", "raw_bytes"};
}

const char* to_string(SampleKind kind) {
    const auto i = static_cast<std::size_t>(kind);
    return i < sample_kind_count ? kind_names[i] : "?";
}

bool parse_sample_kind(const char* name, SampleKind& out) {
    for (int i = 0; i < sample_kind_count; ++i) {
        if (std::strcmp(name, kind_names[i]) == 0) {
            out = static_cast<SampleKind>(i);
            return true;
        }
    }
    return false;
}

}  // namespace cave
