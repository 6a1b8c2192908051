#include "cave/render/view_culling.hpp"

#include <algorithm>
#include <cmath>

namespace cave {

BoundingSphere bounding_sphere(std::span<const vec3> points) {
    if (points.empty()) return {};
    Aabb box;
    for (const vec3& p : points) box.add(p);
    const vec3 centre = 0.5f * (box.min + box.max);
    float radius_squared = 0.0f;
    for (const vec3& p : points) radius_squared = std::max(radius_squared, glm::dot(p - centre, p - centre));
    return {centre, std::sqrt(radius_squared)};
}

BoundingSphere transformed(const BoundingSphere& local, const mat4& model) {
    if (!local.valid()) return local;
    const float scale = std::sqrt(
        std::max({glm::dot(vec3(model[0]), vec3(model[0])), glm::dot(vec3(model[1]), vec3(model[1])), glm::dot(vec3(model[2]), vec3(model[2]))}));
    return {vec3(model * vec4(local.centre, 1.0f)), local.radius * scale};
}

Frustum frustum_from_clip(const mat4& m) {
    // Rows of the clip matrix (glm is column-major: row i is (m[0][i], m[1][i], m[2][i], m[3][i])).
    auto row = [&m](int i) { return vec4(m[0][i], m[1][i], m[2][i], m[3][i]); };
    const vec4 x = row(0), y = row(1), z = row(2), w = row(3);
    Frustum f;
    f.planes = {w + x, w - x, w + y, w - y, z};
    for (vec4& p : f.planes) {
        const float length = glm::length(vec3(p));
        if (length > 0.0f) p /= length;
    }
    return f;
}

bool outside(const Frustum& frustum, const BoundingSphere& sphere) {
    if (!sphere.valid()) return false;
    for (const vec4& p : frustum.planes) {
        if (glm::dot(vec3(p), sphere.centre) + p.w < -sphere.radius) return true;
    }
    return false;
}

}  // namespace cave
