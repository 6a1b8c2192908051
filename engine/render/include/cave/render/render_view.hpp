#pragma once
// What the renderer draws: a list of views into one output image. Display rigs produce
// these (engine/display); the renderer never knows about screens or heads. Conventions
// in cave/core/view.hpp.
#include <cstdint>
#include <string>

#include "cave/core/math.hpp"
#include "cave/core/view.hpp"

namespace cave {

// projection -> Vulkan clip space: y flipped, and x flipped for mirrored views.
mat4 vulkan_clip_from_view(const RenderView& view);

// A view from eye position + orientation (world matrix of a camera entity).
RenderView view_from_camera_matrix(const mat4& camera_world, const mat4& projection, PixelRect viewport, std::string name);

// A camera looking at `bounds` from the front (+z) and a little above, fitting it in a
// vertical field of view `yfov` at aspect `aspect`: what `cave render` uses for a model
// without a camera.
RenderView frame_bounds(const Aabb& bounds, float yfov, float aspect, PixelRect viewport);

}  // namespace cave
