#include "cave/render/draw_list.hpp"

#include <algorithm>
#include <bit>
#include <optional>
#include <tuple>

#include "cave/scene/components.hpp"
#include "cave/scene/skinning.hpp"
#include "cave/scene/transform.hpp"

namespace cave {

namespace {

struct Item {
    // Sorted by (on top, blended, skinned, external, mesh, primitive, material) so batches
    // are contiguous and those on top come last, then by order of appearance so instances
    // within a batch keep entity order.
    bool on_top;
    bool blended;
    bool skinned;
    bool external;
    std::uint32_t mesh;
    std::uint32_t primitive;
    std::uint32_t material;
    std::uint32_t order;
    InstanceData instance;

    auto batch_key() const { return std::tie(on_top, blended, skinned, external, mesh, primitive, material); }
};

thread_local std::vector<Item> t_items;  // reused: no allocation per frame in steady state
thread_local std::vector<mat4> t_palette;

}  // namespace

void DrawList::clear() {
    instances.clear();
    batches.clear();
    lights.directional_direction.clear();
    lights.directional_color.clear();
    lights.point_position.clear();
    lights.point_color.clear();
    smoke.clear();
    joint_matrices.clear();
    lines.clear();
    overlay_lines.clear();
    screen.clear();
    particles[0].clear();
    particles[1].clear();
    particle_flipbook[0] = particle_flipbook[1] = TextureHandle{};
    triangles = 0;
    bounds = Aabb{};
}

void sort_back_to_front(std::span<const ParticleInstance> particles, vec3 eye, std::vector<ParticleInstance>& sorted,
                        std::vector<std::uint64_t>& keys) {
    // One 64-bit key per sprite: the distance squared's bits, inverted so the farthest
    // sorts first (non-negative floats order as their bits do), above the emission index.
    keys.resize(particles.size());
    for (std::size_t i = 0; i < particles.size(); ++i) {
        const vec3 d = vec3(particles[i].position_size) - eye;
        float d2 = glm::dot(d, d);
        if (!(d2 >= 0.0f)) d2 = 0.0f;  // NaN positions (never drawn sensibly): nearest, not a broken order
        keys[i] = (std::uint64_t{~std::bit_cast<std::uint32_t>(d2)} << 32) | static_cast<std::uint32_t>(i);
    }
    std::sort(keys.begin(), keys.end());
    sorted.resize(particles.size());
    for (std::size_t i = 0; i < keys.size(); ++i) sorted[i] = particles[keys[i] & 0xffffffffu];
}

void build_draw_list(World& world, const AssetStore& assets, DrawList& out) {
    out.clear();
    auto& items = t_items;
    items.clear();
    auto add_mesh = [&](MeshHandle mesh_handle, MaterialHandle override_material, const mat4& model, vec4 color,
                        std::optional<std::uint32_t> joint_offset) {
        const Mesh& mesh = assets.get(mesh_handle);
        out.bounds.add(mesh.bounds.transformed(model));
        for (std::uint32_t p = 0; p < mesh.primitives.size(); ++p) {
            const MeshPrimitive& prim = mesh.primitives[p];
            if (prim.topology != Topology::triangles) continue;
            const MaterialHandle material = override_material.valid() ? override_material : prim.material;
            const bool blended = material.valid() && assets.get(material).alpha_mode == AlphaMode::blend;
            const bool on_top = material.valid() && assets.get(material).on_top;
            const bool skinned = joint_offset.has_value() && !prim.joints.empty() && !prim.weights.empty();
            InstanceData instance{model, color, glm::uvec4(skinned ? *joint_offset : 0u, 0u, 0u, 0u)};
            items.push_back(
                {on_top, blended, skinned, false, mesh_handle.index, p, material.index, static_cast<std::uint32_t>(items.size()), instance});
            out.triangles += prim.triangle_count();
        }
    };
    world.view<MeshRenderer, Transform>().each([&](Entity e, MeshRenderer& r, Transform& t) {
        if (!r.visible || !r.mesh.valid()) return;
        std::optional<std::uint32_t> joint_offset;
        if (world.has<SkinnedMesh>(e)) {
            compute_joint_matrices(world, assets, e, t_palette);
            joint_offset = static_cast<std::uint32_t>(out.joint_matrices.size());
            out.joint_matrices.insert(out.joint_matrices.end(), t_palette.begin(), t_palette.end());
        }
        add_mesh(r.mesh, r.material_override, t.world_matrix(), vec4(1.0f), joint_offset);
    });
    world.view<MeshInstances, Transform>().each([&](MeshInstances& m, Transform& t) {
        if (!m.mesh.valid()) return;
        for (const MeshInstance& inst : m.instances) add_mesh(m.mesh, m.material, t.world_matrix() * inst.local, inst.color, std::nullopt);
    });
    world.view<ExternalMeshRenderer, Transform>().each([&](ExternalMeshRenderer& r, Transform& t) {
        const bool blended = r.material.valid() && assets.get(r.material).alpha_mode == AlphaMode::blend;
        const bool on_top = r.material.valid() && assets.get(r.material).on_top;
        out.bounds.add(r.bounds.transformed(t.world_matrix()));
        items.push_back(
            {on_top, blended, false, true, r.mesh_id, 0, r.material.index, static_cast<std::uint32_t>(items.size()), {t.world_matrix(), vec4(1.0f)}});
    });
    // Stable: within a batch, instances keep entity order (deterministic images).
    std::sort(items.begin(), items.end(), [](const Item& a, const Item& b) {
        if (a.batch_key() != b.batch_key()) return a.batch_key() < b.batch_key();
        return a.order < b.order;
    });
    out.instances.reserve(items.size());
    for (std::size_t i = 0; i < items.size(); ++i) {
        const Item& item = items[i];
        if (i == 0 || items[i - 1].batch_key() != item.batch_key()) {
            DrawBatch b;
            b.blended = item.blended;
            b.skinned = item.skinned;
            b.external = item.external;
            b.mesh = MeshHandle{item.mesh};
            b.primitive = item.primitive;
            b.material = MaterialHandle{item.material};
            b.first_instance = static_cast<std::uint32_t>(out.instances.size());
            out.batches.push_back(b);
        }
        out.instances.push_back(item.instance);
        ++out.batches.back().instance_count;
    }

    world.view<DebugLines, Transform>().each([&](DebugLines& d, Transform& t) {
        auto& target = d.depth_test ? out.lines : out.overlay_lines;
        const mat4& m = t.world_matrix();
        for (const LineSegment& s : d.segments) {
            target.push_back({vec3(m * vec4(s.a, 1.0f)), s.color});
            target.push_back({vec3(m * vec4(s.b, 1.0f)), s.color});
        }
    });
    world.view<ParticleSystem>().each([&](ParticleSystem& p) {
        const std::size_t blend = p.blend == ParticleBlend::alpha ? 0 : 1;
        auto& target = out.particles[blend];
        if (p.flipbook.valid() && !out.particle_flipbook[blend].valid()) out.particle_flipbook[blend] = p.flipbook;
        const bool textured = p.flipbook.valid() && p.flipbook == out.particle_flipbook[blend];
        const vec4 layout(0.0f, static_cast<float>(std::max(1u, p.flipbook_columns)), static_cast<float>(std::max(1u, p.flipbook_rows)),
                          std::max(0.0f, p.soft_m));
        for (const Particle& q : p.particles) {
            vec4 sprite = layout;
            sprite.x = textured && q.frame >= 0 ? q.frame : -1.0f;
            target.push_back({vec4(q.position, q.size), q.color, sprite});
        }
    });

    world.view<Light, Transform>().each([&](Light& l, Transform& t) {
        const vec3 radiance = l.color * l.intensity;
        if (l.type == Light::Type::directional) {
            // glTF lights shine down their local -z; the shader wants the direction to the light.
            const vec3 towards = glm::normalize(-vec3(t.world_matrix() * vec4(0, 0, -1, 0)));
            out.lights.directional_direction.emplace_back(towards, 0.0f);
            out.lights.directional_color.push_back(radiance);
        } else {
            out.lights.point_position.emplace_back(t.world_position(), l.range);
            out.lights.point_color.push_back(radiance);
        }
    });
    world.view<SmokeVolume>().each([&](SmokeVolume& v) {
        const bool empty = !(v.max.x > v.min.x && v.max.y > v.min.y && v.max.z > v.min.z);
        if (empty || !(v.extinction_per_m > 0) || out.smoke.size() == max_smoke_volumes) return;
        out.smoke.push_back({vec4(v.min, v.extinction_per_m), vec4(v.max, v.brightness)});
    });
}

}  // namespace cave
