#pragma once
// What the renderer draws: a list of views into one output image. Display rigs produce
// these (engine/display); the renderer never knows about screens or heads.
//
// Conventions: view matrices map world to a right-handed eye space looking down -z;
// projection matrices map eye space to clip space with depth 0..1 and NDC y pointing UP
// (glTF/GLM style). The renderer turns that into Vulkan's y-down clip space, and applies
// flip_x (a mirrored image) in the projection with front faces swapped, because Vulkan
// forbids negative-width viewports.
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
    std::string name;
    Eye eye = Eye::mono;
    vec3 eye_position{0.0f};
    mat4 view{1.0f};
    mat4 projection{1.0f};
    PixelRect viewport;
    bool flip_x = false;
};

// projection -> Vulkan clip space: y flipped, and x flipped for mirrored views.
mat4 vulkan_clip_from_view(const RenderView& view);

// A view from eye position + orientation (world matrix of a camera entity).
RenderView view_from_camera_matrix(const mat4& camera_world, const mat4& projection, PixelRect viewport, std::string name);

// A camera looking at `bounds` from the front (+z) and a little above, fitting it in a
// vertical field of view `yfov` at aspect `aspect`: what `cave render` uses for a model
// without a camera.
RenderView frame_bounds(const Aabb& bounds, float yfov, float aspect, PixelRect viewport);

}  // namespace cave
