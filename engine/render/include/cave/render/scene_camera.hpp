#pragma once
// Choosing what to look through in a scene: a named camera entity, else the primary
// camera, else the first camera, else (no camera at all) an automatic view framing
// everything drawn.
#include <optional>
#include <string>

#include "cave/ecs/world.hpp"
#include "cave/render/draw_list.hpp"
#include "cave/render/render_view.hpp"

namespace cave {

// Throws std::invalid_argument listing the cameras when `name` is given and not found.
std::optional<Entity> find_camera(World& world, const std::string& name = "");

// The view through `camera` (its world matrix must be current) filling `viewport`.
RenderView camera_view(World& world, Entity camera, PixelRect viewport);

// find_camera, else frame_bounds(draws.bounds).
RenderView choose_view(World& world, const DrawList& draws, PixelRect viewport, const std::string& camera_name = "");

}  // namespace cave
