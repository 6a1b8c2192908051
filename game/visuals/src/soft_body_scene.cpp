#include "cave/visuals/soft_body_scene.hpp"

#include <algorithm>
#include <array>
#include <functional>
#include <map>
#include <memory>

#include "cave/physics/cloth.hpp"
#include "cave/physics/soft_body.hpp"
#include "cave/physics/voxel_body.hpp"
#include "cave/scene/transform.hpp"
#include "cave/visuals/soft_body_mesh.hpp"

namespace cave {

namespace {

// Big enough for the paper's scenes (14,400 particles), small enough that a typo in a
// scene file cannot ask for gigabytes.
constexpr std::uint64_t max_particles = 200000;

PbdSettings read_settings(const ConfigNode& n) {
    n.expect_only({"dt", "iterations", "substeps", "gravity", "wind", "wind_drag", "damping", "max_speed", "collision_margin"});
    PbdSettings s;
    s.dt = n.positive_or("dt", s.dt);
    s.iterations = static_cast<int>(n.get_or<std::uint32_t>("iterations", static_cast<std::uint32_t>(s.iterations)));
    if (s.iterations < 1 || s.iterations > 1000) n["iterations"].fail("must be 1 to 1000");
    s.substeps = static_cast<int>(n.get_or<std::uint32_t>("substeps", static_cast<std::uint32_t>(s.substeps)));
    if (s.substeps < 1 || s.substeps > 100) n["substeps"].fail("must be 1 to 100");
    s.gravity = n.get_or<vec3>("gravity", s.gravity);
    s.wind = n.get_or<vec3>("wind", s.wind);
    s.wind_drag = n.non_negative_or("wind_drag", s.wind_drag);
    s.damping = n.non_negative_or("damping", s.damping);
    s.max_speed = n.positive_or("max_speed", s.max_speed);
    s.collision_margin = n.non_negative_or("collision_margin", s.collision_margin);
    return s;
}

Collider read_collider(const ConfigNode& n) {
    n.expect_only({"plane", "sphere", "capsule", "friction"});
    Collider c;
    const int kinds = static_cast<int>(n.has("plane")) + static_cast<int>(n.has("sphere")) + static_cast<int>(n.has("capsule"));
    if (kinds != 1) n.fail("give exactly one of plane, sphere or capsule");
    if (auto p = n.find("plane")) {
        p->expect_only({"point", "normal"});
        c.kind = Collider::Kind::plane;
        c.a = p->get_or<vec3>("point", vec3(0.0f));
        const vec3 normal = p->get<vec3>("normal");
        if (!(glm::length(normal) > 1e-6f)) (*p)["normal"].fail("must not be zero");
        c.b = glm::normalize(normal);
    } else if (auto s = n.find("sphere")) {
        s->expect_only({"centre", "radius"});
        c.kind = Collider::Kind::sphere;
        c.a = s->get<vec3>("centre");
        c.radius = s->positive_or("radius", 0.0f);
    } else {
        const ConfigNode cap = n["capsule"];
        cap.expect_only({"a", "b", "radius"});
        c.kind = Collider::Kind::capsule;
        c.a = cap.get<vec3>("a");
        c.b = cap.get<vec3>("b");
        c.radius = cap.positive_or("radius", 0.0f);
    }
    c.friction = n.get_or<float>("friction", c.friction);
    if (!(c.friction >= 0.0f && c.friction <= 1.0f)) n["friction"].fail("must be 0 to 1");
    return c;
}

vec3 transform_point(const mat4& m, vec3 p) { return vec3(m * vec4(p, 1.0f)); }
vec3 transform_vector(const mat4& m, vec3 v) { return vec3(m * vec4(v, 0.0f)); }

// A cloth: the ClothSpec's fields, its corner and extents in the entity's frame.
std::vector<std::uint32_t> read_cloth(const ConfigNode& n, const mat4& placement, PbdSystem& system) {
    n.expect_only({"origin", "u", "v", "columns", "rows", "mass", "bending", "pin_first_row"});
    ClothSpec spec;
    spec.origin = transform_point(placement, n.get_or<vec3>("origin", spec.origin));
    spec.u = transform_vector(placement, n.get_or<vec3>("u", spec.u));
    spec.v = transform_vector(placement, n.get_or<vec3>("v", spec.v));
    spec.columns = n.get_or<std::uint32_t>("columns", spec.columns);
    spec.rows = n.get_or<std::uint32_t>("rows", spec.rows);
    if (spec.columns < 2) n["columns"].fail("a cloth needs at least 2 columns");
    if (spec.rows < 2) n["rows"].fail("a cloth needs at least 2 rows");
    if (std::uint64_t{spec.columns} * spec.rows > max_particles) n.fail("more than " + std::to_string(max_particles) + " particles");
    if (!(glm::length(glm::cross(spec.u, spec.v)) > 1e-8f)) n.fail("u and v must span an area (non-zero and not parallel)");
    spec.mass = n.positive_or("mass", spec.mass);
    spec.bending = n.get_or<bool>("bending", spec.bending);
    spec.pin_first_row = n.get_or<bool>("pin_first_row", spec.pin_first_row);
    const ClothRange range = add_cloth(system, spec);
    return cloth_triangles(spec, range.first_particle);
}

// The faces that belong to one tetrahedron only, turned to face away from it.
std::vector<std::uint32_t> tetrahedra_surface(const PbdSystem& system) {
    const auto& tets = system.volume.particles;
    const auto& x = system.particles.position;
    std::map<std::array<std::uint32_t, 3>, int> count;
    const auto key = [](std::uint32_t a, std::uint32_t b, std::uint32_t c) {
        std::array<std::uint32_t, 3> k{a, b, c};
        std::sort(k.begin(), k.end());
        return k;
    };
    constexpr std::size_t faces[4][4] = {{0, 1, 2, 3}, {0, 1, 3, 2}, {0, 2, 3, 1}, {1, 2, 3, 0}};  // three corners, then the one opposite
    for (std::size_t t = 0; t + 3 < tets.size(); t += 4)
        for (const auto& f : faces) ++count[key(tets[t + f[0]], tets[t + f[1]], tets[t + f[2]])];
    std::vector<std::uint32_t> surface;
    for (std::size_t t = 0; t + 3 < tets.size(); t += 4) {
        for (const auto& f : faces) {
            std::uint32_t a = tets[t + f[0]], b = tets[t + f[1]], c = tets[t + f[2]];
            if (count[key(a, b, c)] != 1) continue;
            const std::uint32_t opposite = tets[t + f[3]];
            if (glm::dot(glm::cross(x[b] - x[a], x[c] - x[a]), x[opposite] - x[a]) > 0.0f) std::swap(b, c);
            surface.insert(surface.end(), {a, b, c});
        }
    }
    return surface;
}

// A voxel body: a box of voxels, or those inside the ball the box holds.
void read_voxels(const ConfigNode& n, const mat4& placement, PbdSystem& system) {
    n.expect_only({"origin", "voxel", "dims", "shape", "mass"});
    const vec3 origin = n.get_or<vec3>("origin", vec3(0.0f));
    const float voxel = n.positive_or("voxel", 0.1f);
    const ConfigNode dims_node = n["dims"];
    if (!dims_node.is_array() || dims_node.size() != 3) dims_node.fail_expected("[i, j, k] voxel counts");
    glm::ivec3 dims;
    for (int a = 0; a < 3; ++a) {
        const std::uint32_t d = dims_node[static_cast<std::size_t>(a)].as_uint32();
        if (d < 1 || d > 1000) dims_node[static_cast<std::size_t>(a)].fail("must be 1 to 1000");
        dims[a] = static_cast<int>(d);
    }
    const std::uint64_t corners = std::uint64_t(dims.x + 1) * std::uint64_t(dims.y + 1) * std::uint64_t(dims.z + 1);
    if (corners > max_particles) dims_node.fail("more than " + std::to_string(max_particles) + " particles");
    const std::string shape = n.get_or<std::string>("shape", "box");
    const vec3 centre = origin + 0.5f * voxel * vec3(dims);
    const float ball = 0.5f * voxel * static_cast<float>(std::min({dims.x, dims.y, dims.z}));
    std::function<bool(vec3)> inside;
    if (shape == "box") inside = [](vec3) { return true; };
    else if (shape == "ball") inside = [centre, ball](vec3 p) { return glm::length(p - centre) <= ball; };
    else n["shape"].fail("expected \"box\" or \"ball\", got \"" + shape + "\"");
    const float mass = n.positive_or("mass", 1.0f);
    const std::uint32_t first = static_cast<std::uint32_t>(system.particles.size());
    add_voxel_body(system, origin, voxel, dims, inside, mass);
    // Built in the entity's frame, then placed.
    auto& x = system.particles.position;
    for (std::size_t i = first; i < x.size(); ++i) x[i] = transform_point(placement, x[i]);
    if (system.particles.size() == first) n.fail("the shape holds no voxel");
}

void read_soft_body(World& world, AssetStore& assets, Entity e, const ConfigNode& n, const std::filesystem::path&) {
    n.expect_only({"cloth", "voxels", "settings", "compliance", "solver", "colliders", "material"});
    if (n.has("cloth") == n.has("voxels")) n.fail("give exactly one of cloth or voxels");
    const Transform& transform = world.get<Transform>(e);
    if (!transform.parent().is_null()) n.fail("a soft body must be a top-level entity (its particles live in world space)");
    const mat4 placement = compute_world_matrix(world, e);

    SoftBody body;
    body.system = std::make_shared<PbdSystem>();
    PbdSystem& system = *body.system;
    if (auto s = n.find("settings")) system.settings = read_settings(*s);
    if (auto list = n.find("colliders")) {
        for (const ConfigNode& c : list->elements()) system.colliders.push_back(read_collider(c));  // in world coordinates
    }
    if (auto c = n.find("cloth")) body.surface = read_cloth(*c, placement, system);
    else read_voxels(n["voxels"], placement, system);
    if (auto c = n.find("compliance")) {
        c->expect_only({"stretch", "bending", "volume"});
        system.stretch.compliance = c->non_negative_or("stretch", 0.0f);
        system.bending.compliance = c->non_negative_or("bending", 0.0f);
        system.volume.compliance = c->non_negative_or("volume", 0.0f);
    }
    const std::string solver = n.get_or<std::string>("solver", "colour_parallel");
    if (solver == "serial") body.solver = PbdSolver::serial;
    else if (solver == "colour_parallel") body.solver = PbdSolver::colour_parallel;
    else n["solver"].fail("expected \"colour_parallel\" or \"serial\", got \"" + solver + "\"");
    system.finalize();
    if (n.has("voxels")) body.surface = tetrahedra_surface(system);

    Material material;
    material.name = "soft body";
    material.metallic = 0.0f;
    material.roughness = 0.8f;
    material.double_sided = n.has("cloth");  // a cloth is seen from both sides
    if (auto m = n.find("material")) material = read_scene_material(*m);
    attach_soft_body(world, assets, e, std::move(body), material);
}

}  // namespace

void add_soft_body_reader(ComponentReaders& readers) { readers.add("soft_body", read_soft_body); }

ComponentReaders game_scene_components() {
    ComponentReaders readers;
    add_soft_body_reader(readers);
    return readers;
}

}  // namespace cave
