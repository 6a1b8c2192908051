#pragma once
// The crowd's stand-in figure until models are generated: a low-poly standing mannequin,
// 1.75 m tall, feet at the origin, facing -z.
#include <utility>
#include <vector>

#include "cave/scene/assets.hpp"

namespace cave {

// Parts (each with its placement) merged into one primitive.
MeshPrimitive merged(const std::vector<std::pair<MeshPrimitive, mat4>>& parts);
MeshPrimitive mannequin();

}  // namespace cave
