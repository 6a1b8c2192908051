#include "cave/physics/cloth.hpp"

#include <map>
#include <utility>
#include <vector>

namespace cave {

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
    const auto id = [&](std::uint32_t i, std::uint32_t j) { return r.first_particle + j * nu + i; };
    // Two triangles per quad, split along the (i, j) - (i + 1, j + 1) diagonal.
    std::vector<std::array<std::uint32_t, 3>> triangles;
    for (std::uint32_t j = 0; j + 1 < nv; ++j) {
        for (std::uint32_t i = 0; i + 1 < nu; ++i) {
            triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
            triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
        }
    }
    // Every edge once, in a stable order, with the vertices opposite it.
    std::map<std::pair<std::uint32_t, std::uint32_t>, std::vector<std::uint32_t>> edges;
    for (const auto& t : triangles) {
        for (int k = 0; k < 3; ++k) {
            const std::uint32_t a = t[static_cast<std::size_t>(k)], b = t[static_cast<std::size_t>((k + 1) % 3)],
                                o = t[static_cast<std::size_t>((k + 2) % 3)];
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
