#include "cave/physics/voxel_body.hpp"

#include <map>
#include <set>
#include <vector>

namespace cave {

VoxelBodyRange add_voxel_body(PbdSystem& s, vec3 origin, float voxel, glm::ivec3 dims, const std::function<bool(vec3)>& inside, float mass) {
    VoxelBodyRange r;
    r.first_particle = static_cast<std::uint32_t>(s.particles.size());
    std::map<std::array<int, 3>, std::uint32_t> corner;
    std::vector<std::array<int, 3>> voxels;
    for (int k = 0; k < dims.z; ++k)
        for (int j = 0; j < dims.y; ++j)
            for (int i = 0; i < dims.x; ++i)
                if (inside(origin + voxel * vec3(static_cast<float>(i) + 0.5f, static_cast<float>(j) + 0.5f, static_cast<float>(k) + 0.5f)))
                    voxels.push_back({i, j, k});
    // Particles first (shared corners once, in a stable order), masses once the count is known.
    for (const auto& v : voxels)
        for (int dz = 0; dz < 2; ++dz)
            for (int dy = 0; dy < 2; ++dy)
                for (int dx = 0; dx < 2; ++dx) {
                    const std::array<int, 3> c{v[0] + dx, v[1] + dy, v[2] + dz};
                    if (corner.count(c)) continue;
                    corner[c] =
                        s.particles.add(origin + voxel * vec3(static_cast<float>(c[0]), static_cast<float>(c[1]), static_cast<float>(c[2])), 1.0f);
                }
    r.particle_count = static_cast<std::uint32_t>(s.particles.size()) - r.first_particle;
    const float inv_m = r.particle_count > 0 ? static_cast<float>(r.particle_count) / mass : 0.0f;
    for (std::uint32_t p = r.first_particle; p < r.first_particle + r.particle_count; ++p) s.particles.inv_mass[p] = inv_m;

    std::set<std::pair<std::uint32_t, std::uint32_t>> edges;
    const auto tet = [&](std::uint32_t a, std::uint32_t b, std::uint32_t c, std::uint32_t d) {
        const vec3 pa = s.particles.position[a], pb = s.particles.position[b], pc = s.particles.position[c], pd = s.particles.position[d];
        if (glm::dot(glm::cross(pb - pa, pc - pa), pd - pa) < 0) std::swap(c, d);  // positive volume
        s.add_tetrahedron(a, b, c, d);
        ++r.tetrahedra;
        const std::uint32_t v[4] = {a, b, c, d};
        for (int x = 0; x < 4; ++x)
            for (int y = x + 1; y < 4; ++y) edges.insert({std::min(v[x], v[y]), std::max(v[x], v[y])});
    };
    for (const auto& v : voxels) {
        const auto at = [&](int dx, int dy, int dz) { return corner.at({v[0] + dx, v[1] + dy, v[2] + dz}); };
        const std::uint32_t c000 = at(0, 0, 0), c100 = at(1, 0, 0), c010 = at(0, 1, 0), c110 = at(1, 1, 0);
        const std::uint32_t c001 = at(0, 0, 1), c101 = at(1, 0, 1), c011 = at(0, 1, 1), c111 = at(1, 1, 1);
        if ((v[0] + v[1] + v[2]) % 2 == 0) {
            tet(c000, c100, c010, c001);
            tet(c110, c100, c010, c111);
            tet(c101, c100, c001, c111);
            tet(c011, c010, c001, c111);
            tet(c100, c010, c001, c111);
        } else {
            tet(c100, c000, c110, c101);
            tet(c010, c000, c110, c011);
            tet(c001, c000, c101, c011);
            tet(c111, c110, c101, c011);
            tet(c000, c110, c101, c011);
        }
    }
    for (const auto& [a, b] : edges) s.add_stretch(a, b);
    r.stretch = static_cast<std::uint32_t>(edges.size());
    return r;
}

}  // namespace cave
