#include "cave/physics/cloth.hpp"

#include <algorithm>
#include <map>
#include <utility>
#include <vector>

namespace cave {

std::vector<std::uint32_t> cloth_triangles(const ClothSpec& spec, std::uint32_t first_particle) {
    std::vector<std::uint32_t> triangles;
    for (std::uint32_t j = 0; j + 1 < spec.rows; ++j) {
        for (std::uint32_t i = 0; i + 1 < spec.columns; ++i) {
            const std::uint32_t a = first_particle + j * spec.columns + i, b = a + 1, c = a + spec.columns + 1, d = a + spec.columns;
            triangles.insert(triangles.end(), {a, b, c, a, c, d});
        }
    }
    return triangles;
}

ClothRange add_cloth(PbdSystem& s, const ClothSpec& spec) {
    ClothRange r;
    r.first_particle = static_cast<std::uint32_t>(s.particles.size());
    const std::uint32_t nu = spec.columns, nv = spec.rows;
    const float inv_m = static_cast<float>(nu * nv) / spec.mass;
    for (std::uint32_t j = 0; j < nv; ++j) {
        for (std::uint32_t i = 0; i < nu; ++i) {
            const vec3 p = spec.origin + spec.u * (nu > 1 ? static_cast<float>(i) / static_cast<float>(nu - 1) : 0.0f) +
                           spec.v * (nv > 1 ? static_cast<float>(j) / static_cast<float>(nv - 1) : 0.0f);
            s.particles.add(p, spec.pin_first_row && j == 0 ? 0.0f : inv_m);
        }
    }
    r.particle_count = nu * nv;
    const std::vector<std::uint32_t> triangles = cloth_triangles(spec, r.first_particle);
    // Every edge once, in a stable order, with the vertices opposite it.
    std::map<std::pair<std::uint32_t, std::uint32_t>, std::vector<std::uint32_t>> edges;
    for (std::size_t t = 0; t + 2 < triangles.size(); t += 3) {
        for (std::size_t k = 0; k < 3; ++k) {
            const std::uint32_t a = triangles[t + k], b = triangles[t + (k + 1) % 3], o = triangles[t + (k + 2) % 3];
            edges[{std::min(a, b), std::max(a, b)}].push_back(o);
        }
    }
    for (const auto& [e, opposite] : edges) {
        s.add_stretch(e.first, e.second);
        ++r.stretch;
        if (spec.bending && opposite.size() == 2) {
            s.add_bending(e.first, e.second, opposite[0], opposite[1]);
            ++r.bending;
        }
    }
    return r;
}

}  // namespace cave
