#include "cave/visuals/soft_body_mesh.hpp"

#include "cave/ecs/world.hpp"
#include "cave/scene/components.hpp"
#include "cave/scene/transform.hpp"

namespace cave {

void write_particle_mesh(std::span<const vec3> x, std::span<const std::uint32_t> triangles, MeshPrimitive& prim) {
    prim.positions.assign(x.begin(), x.end());
    prim.normals.assign(x.size(), vec3(0.0f));
    for (std::size_t t = 0; t + 2 < triangles.size(); t += 3) {
        const std::uint32_t a = triangles[t], b = triangles[t + 1], c = triangles[t + 2];
        const vec3 n = glm::cross(x[b] - x[a], x[c] - x[a]);  // area-weighted
        prim.normals[a] += n;
        prim.normals[b] += n;
        prim.normals[c] += n;
    }
    Aabb bounds;
    for (vec3& n : prim.normals) {
        const float len = glm::length(n);
        n = len > 1e-12f ? n / len : vec3(0, 1, 0);
    }
    for (const vec3& p : x) bounds.add(p);
    prim.bounds = bounds;
}

namespace {
void write_mesh(const SoftBody& body, MeshPrimitive& prim) { write_particle_mesh(body.system->particles.position, body.surface, prim); }
}  // namespace

void attach_soft_body(World& world, AssetStore& assets, Entity e, SoftBody body, const Material& material) {
    Mesh mesh;
    mesh.name = world.has<Name>(e) ? world.get<Name>(e).value : "soft body";
    mesh.dynamic = true;
    MeshPrimitive prim;
    prim.normals.assign(body.system->particles.size(), vec3(0, 1, 0));
    prim.indices = body.surface;
    prim.material = assets.add(material);
    write_mesh(body, prim);
    mesh.bounds = prim.bounds;
    mesh.primitives.push_back(std::move(prim));
    const MeshHandle handle = assets.add(std::move(mesh));
    if (!world.has<Transform>(e)) world.add<Transform>(e);
    world.get<Transform>(e).set_local_matrix(mat4(1.0f));  // particles are in world space
    world.add<MeshRenderer>(e, MeshRenderer{handle, {}, true});
    world.add<SoftBody>(e, std::move(body));
}

Entity spawn_cloth(World& world, AssetStore& assets, const ClothSpec& spec, const Material& material, const PbdSettings& settings,
                   std::vector<Collider> colliders) {
    SoftBody body;
    body.system = std::make_shared<PbdSystem>();
    body.system->settings = settings;
    body.system->colliders = std::move(colliders);
    add_cloth(*body.system, spec);
    body.system->finalize();
    body.surface = cloth_triangles(spec, 0);
    const Entity e = world.create();
    world.add<Name>(e, Name{"Cloth"});
    attach_soft_body(world, assets, e, std::move(body), material);
    return e;
}

void add_soft_body_mesh_system(Schedule& schedule, AssetStore& assets) {
    schedule.add(Phase::late_update, "physics.soft_body_mesh", [&assets](World& world, const FrameContext&) {
        world.view<SoftBody, MeshRenderer>().each([&](SoftBody& body, MeshRenderer& renderer) {
            if (!body.system || !renderer.mesh.valid()) return;
            Mesh& mesh = assets.edit(renderer.mesh);
            write_mesh(body, mesh.primitives.at(0));
            mesh.bounds = mesh.primitives[0].bounds;
        });
    });
}

}  // namespace cave
