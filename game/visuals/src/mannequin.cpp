#include "cave/visuals/mannequin.hpp"

#include "cave/scene/primitives.hpp"

namespace cave {

MeshPrimitive merged(const std::vector<std::pair<MeshPrimitive, mat4>>& parts) {
    MeshPrimitive out;
    for (const auto& [p, m] : parts) {
        const auto base = static_cast<std::uint32_t>(out.positions.size());
        for (std::size_t i = 0; i < p.positions.size(); ++i) {
            out.positions.push_back(vec3(m * vec4(p.positions[i], 1.0f)));
            out.normals.push_back(glm::normalize(vec3(m * vec4(p.normals[i], 0.0f))));
            out.uvs.push_back(p.uvs[i]);
        }
        for (std::uint32_t i : p.indices) out.indices.push_back(base + i);
    }
    compute_bounds(out);
    return out;
}

MeshPrimitive mannequin() {
    auto at = [](vec3 t, vec3 s) { return glm::scale(glm::translate(mat4(1.0f), t), s); };
    return merged({{make_sphere(0.12f, 10, 6), at({0, 1.62f, 0}, vec3(1))},
                   {make_cube(1.0f), at({0, 1.2f, 0}, {0.38f, 0.55f, 0.22f})},
                   {make_cube(1.0f), at({-0.1f, 0.47f, 0}, {0.14f, 0.9f, 0.16f})},
                   {make_cube(1.0f), at({0.1f, 0.47f, 0}, {0.14f, 0.9f, 0.16f})},
                   {make_cube(1.0f), at({-0.25f, 1.15f, 0}, {0.1f, 0.6f, 0.12f})},
                   {make_cube(1.0f), at({0.25f, 1.15f, 0}, {0.1f, 0.6f, 0.12f})}});
}

}  // namespace cave
