#include "cave/visuals/building_geometry.hpp"

#include <cmath>

namespace cave {

mat4 box_matrix(vec3 min, vec3 max) { return glm::scale(glm::translate(mat4(1.0f), (min + max) * 0.5f), max - min); }

namespace {
// A slab under a floor area (its top face is the floor); a ramp is a tilted slab.
mat4 floor_matrix(const training::FloorArea& f) {
    constexpr float thickness = 0.15f;
    if (f.y0 == f.y1) return box_matrix(vec3(f.min.x, f.y0 - thickness, f.min.y), vec3(f.max.x, f.y0, f.max.y));
    const float run = f.ramp_along_x ? f.max.x - f.min.x : f.max.y - f.min.y;
    const float rise = f.y1 - f.y0;
    const float length = std::sqrt(run * run + rise * rise);
    const vec3 centre((f.min.x + f.max.x) / 2, (f.y0 + f.y1) / 2 - thickness / 2, (f.min.y + f.max.y) / 2);
    mat4 m = glm::translate(mat4(1.0f), centre);
    if (f.ramp_along_x) {
        m = glm::rotate(m, std::atan2(rise, run), vec3(0, 0, 1));
        return glm::scale(m, vec3(length, thickness, f.max.y - f.min.y));
    }
    m = glm::rotate(m, -std::atan2(rise, run), vec3(1, 0, 0));  // rising towards +z
    return glm::scale(m, vec3(f.max.x - f.min.x, thickness, length));
}
}  // namespace

std::vector<BuildingPart> building_parts(const training::Building& building) {
    std::vector<BuildingPart> parts;
    for (const training::Box3& b : building.boxes()) parts.push_back({b.name, box_matrix(b.min, b.max), vec4(b.color, 1.0f)});
    for (const training::FloorArea& f : building.floors())
        if (f.visible)
            parts.push_back(
                {f.y0 == f.y1 ? "floor" : "ramp", floor_matrix(f), f.y0 < -1.0f ? vec4(0.45f, 0.45f, 0.47f, 1) : vec4(0.62f, 0.55f, 0.45f, 1)});
    return parts;
}

}  // namespace cave
