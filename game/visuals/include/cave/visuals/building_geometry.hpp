#pragma once
// The static parts of a scenario's building as placed unit cubes: the walls (openings cut
// out), the furniture, the vehicles and the floor slabs (ramps tilted). What the game draws
// and what `cave make-models` writes as glTF.
#include <string>
#include <vector>

#include "cave/core/math.hpp"
#include "cave/training/building.hpp"

namespace cave {

struct BuildingPart {
    std::string name;
    mat4 matrix{1.0f};  // places a unit cube centred at the origin
    vec4 color{1.0f};
};

mat4 box_matrix(vec3 min, vec3 max);
std::vector<BuildingPart> building_parts(const training::Building& building);

}  // namespace cave
