#pragma once
// Built-in meshes made in code, so scenes need no downloaded assets for simple shapes.
#include <optional>
#include <string_view>

#include "cave/scene/assets.hpp"

namespace cave {

MeshPrimitive make_cube(float size = 1.0f);  // centred, 24 vertices
MeshPrimitive make_plane(float width = 1.0f, float depth = 1.0f);  // in XZ, facing +y
MeshPrimitive make_sphere(float radius = 0.5f, int segments = 24, int rings = 16);

// "cube", "plane" or "sphere" with default sizes; nullopt for another name.
std::optional<MeshPrimitive> make_primitive(std::string_view name);

}  // namespace cave
