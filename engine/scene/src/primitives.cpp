#include "cave/scene/primitives.hpp"

#include <cmath>

namespace cave {

MeshPrimitive make_cube(float size) {
    MeshPrimitive p;
    const float h = size * 0.5f;
    // Each face: normal, then two in-face axes (u, v) with u x v = normal (CCW outside).
    const vec3 faces[6][3] = {
        {{1, 0, 0}, {0, 0, -1}, {0, 1, 0}}, {{-1, 0, 0}, {0, 0, 1}, {0, 1, 0}}, {{0, 1, 0}, {1, 0, 0}, {0, 0, -1}},
        {{0, -1, 0}, {1, 0, 0}, {0, 0, 1}}, {{0, 0, 1}, {1, 0, 0}, {0, 1, 0}},  {{0, 0, -1}, {-1, 0, 0}, {0, 1, 0}},
    };
    for (const auto& f : faces) {
        const auto base = static_cast<std::uint32_t>(p.positions.size());
        const vec2 corners[4] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
        for (const vec2& c : corners) {
            p.positions.push_back((f[0] + c.x * f[1] + c.y * f[2]) * h);
            p.normals.push_back(f[0]);
            p.uvs.push_back(vec2((c.x + 1) * 0.5f, (1 - c.y) * 0.5f));
        }
        for (std::uint32_t i : {0u, 1u, 2u, 0u, 2u, 3u}) p.indices.push_back(base + i);
    }
    compute_bounds(p);
    return p;
}

MeshPrimitive make_plane(float width, float depth) {
    MeshPrimitive p;
    const float w = width * 0.5f, d = depth * 0.5f;
    p.positions = {{-w, 0, d}, {w, 0, d}, {w, 0, -d}, {-w, 0, -d}};
    p.normals.assign(4, vec3(0, 1, 0));
    p.uvs = {{0, 1}, {1, 1}, {1, 0}, {0, 0}};
    p.indices = {0, 1, 2, 0, 2, 3};
    compute_bounds(p);
    return p;
}

MeshPrimitive make_sphere(float radius, int segments, int rings) {
    MeshPrimitive p;
    constexpr float pi = 3.14159265358979323846f;
    for (int r = 0; r <= rings; ++r) {
        const float v = static_cast<float>(r) / static_cast<float>(rings);
        const float phi = v * pi;
        for (int s = 0; s <= segments; ++s) {
            const float u = static_cast<float>(s) / static_cast<float>(segments);
            const float theta = u * 2.0f * pi;
            const vec3 n(std::sin(phi) * std::cos(theta), std::cos(phi), -std::sin(phi) * std::sin(theta));
            p.positions.push_back(n * radius);
            p.normals.push_back(n);
            p.uvs.emplace_back(u, v);
        }
    }
    const auto stride = static_cast<std::uint32_t>(segments + 1);
    for (std::uint32_t r = 0; r < static_cast<std::uint32_t>(rings); ++r) {
        for (std::uint32_t s = 0; s < static_cast<std::uint32_t>(segments); ++s) {
            const std::uint32_t a = r * stride + s, b = a + stride;
            for (std::uint32_t i : {a, b, a + 1, a + 1, b, b + 1}) p.indices.push_back(i);
        }
    }
    compute_bounds(p);
    return p;
}

std::optional<MeshPrimitive> make_primitive(std::string_view name) {
    if (name == "cube") return make_cube();
    if (name == "plane") return make_plane();
    if (name == "sphere") return make_sphere();
    return std::nullopt;
}

}  // namespace cave
