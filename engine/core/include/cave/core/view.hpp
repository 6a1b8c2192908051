#pragma once
// One view into an output image: what a display rig makes and the renderer draws
// (RenderView: the ECS already has a View, its query type).
//
// Conventions: `view` maps world (or rig) space to a right-handed eye space looking down
// -z; `projection` maps eye space to clip space with depth 0..1 and NDC y pointing UP
// (glTF/GLM style; the renderer flips y for Vulkan). `viewport` is in pixels from the
// top-left of the output image. `flip_x` mirrors the image (the renderer does it in the
// projection with front faces swapped: Vulkan forbids negative-width viewports).
#include <cstdint>
#include <string>

#include "cave/core/math.hpp"

namespace cave {

enum class Eye { mono, left, right };
const char* to_string(Eye eye);

struct PixelRect {
    std::int32_t x = 0;  // from the left of the output image
    std::int32_t y = 0;  // from the top
    std::uint32_t width = 0;
    std::uint32_t height = 0;
};

struct RenderView {
    std::string name;  // the screen (or camera) it belongs to
    Eye eye = Eye::mono;
    vec3 eye_position{0.0f};
    mat4 view{1.0f};
    mat4 projection{1.0f};
    PixelRect viewport;
    bool flip_x = false;
    std::uint32_t image = 0;  // which output image (stereo pairs: 0 left, 1 right)
};

}  // namespace cave
