#include <iostream>
#include <sstream>

#include "cave/scene/behaviour.hpp"
#include "cave/scene/components.hpp"
#include "cave/scene/gltf_import.hpp"
#include "cave/scene/scene_loader.hpp"
#include "cave/scene/transform.hpp"
#include "cave/options/args.hpp"
#include "commands.hpp"
#include "cave/visuals/soft_body_scene.hpp"

namespace cave {

namespace {

constexpr const char* scene_info_usage = R"(usage: cave scene-info FILE [--json]

Loads a scene (.json) or a glTF model (.gltf, .glb) and prints its entity tree:
names, positions and components, with mesh and bounds statistics.
A file that fails to load prints the error (file, field, problem) and exits 1.
)";

std::string vec_text(vec3 v) {
    std::ostringstream s;
    s << "(" << v.x << ", " << v.y << ", " << v.z << ")";
    return s.str();
}

Json entity_json(World& world, const AssetStore& assets, Entity e) {
    Json j;
    j["name"] = world.has<Name>(e) ? world.get<Name>(e).value : "";
    const auto& t = world.get<Transform>(e);
    j["position"] = {t.position().x, t.position().y, t.position().z};
    j["world_position"] = {t.world_position().x, t.world_position().y, t.world_position().z};
    Json components = Json::array();
    if (auto* mr = world.try_get<MeshRenderer>(e)) {
        const Mesh& mesh = assets.get(mr->mesh);
        std::size_t vertices = 0, triangles = 0;
        for (const auto& p : mesh.primitives) {
            vertices += p.vertex_count();
            triangles += p.triangle_count();
        }
        components.push_back({{"type", "MeshRenderer"}, {"mesh", mesh.name}, {"vertices", vertices}, {"triangles", triangles}});
    }
    if (auto* c = world.try_get<Camera>(e)) {
        components.push_back({{"type", "Camera"},
                              {"projection", c->projection == Camera::Projection::perspective ? "perspective" : "orthographic"},
                              {"yfov_deg", glm::degrees(c->yfov)},
                              {"znear", c->znear},
                              {"zfar", c->zfar}});
    }
    if (world.has<Light>(e)) components.push_back({{"type", "Light"}});
    if (world.has<AudioSource>(e)) components.push_back({{"type", "AudioSource"}, {"clip", world.get<AudioSource>(e).clip}});
    if (auto* b = world.try_get<Behaviour>(e)) components.push_back({{"type", "Behaviour"}, {"scripts", b->scripts.size()}});
    if (auto* a = world.try_get<Animator>(e)) {
        const auto& clip = assets.get(a->clip);
        components.push_back({{"type", "Animator"}, {"clip", clip.name}, {"duration", clip.duration}});
    }
    if (auto* s = world.try_get<SkinnedMesh>(e)) components.push_back({{"type", "SkinnedMesh"}, {"joints", s->joints.size()}});
    j["components"] = components;
    Json children = Json::array();
    for (Entity c : children_of(world, e)) children.push_back(entity_json(world, assets, c));
    if (!children.empty()) j["children"] = children;
    return j;
}

void print_tree(const Json& j, int depth) {
    std::cout << std::string(static_cast<std::size_t>(depth) * 2, ' ') << "- " << j["name"].get<std::string>() << " at "
              << vec_text(vec3(j["world_position"][0].get<float>(), j["world_position"][1].get<float>(), j["world_position"][2].get<float>()));
    for (const auto& c : j["components"]) {
        std::cout << " [" << c["type"].get<std::string>();
        if (c.contains("vertices")) std::cout << " " << c["vertices"] << " vertices, " << c["triangles"] << " triangles";
        if (c.contains("clip")) std::cout << " " << c["clip"].get<std::string>();
        std::cout << "]";
    }
    std::cout << "\n";
    if (j.contains("children")) {
        for (const auto& c : j["children"]) print_tree(c, depth + 1);
    }
}

}  // namespace

int cmd_scene_info(const std::vector<std::string>& argv) {
    const cli::Args args(argv, {{}, {"help", "json"}, 1});
    if (args.flag("help")) {
        std::cout << scene_info_usage;
        return 0;
    }
    if (args.positional().empty()) throw cli::UsageError("scene-info needs a FILE (.json, .gltf or .glb)");
    const std::filesystem::path file = args.positional()[0];

    World world;
    AssetStore assets;
    const BehaviourRegistry behaviours = BehaviourRegistry::with_builtins();
    std::vector<Entity> roots;
    Aabb bounds;
    std::string ext = file.extension().string();
    if (ext == ".gltf" || ext == ".glb") {
        const GltfModel model = import_gltf(file, assets);
        roots = instantiate_gltf(world, model, null_entity).roots;
        bounds = model.bounds;
    } else {
        const ComponentReaders components = game_scene_components();
        roots = SceneLoader(world, assets, behaviours, &components).load_file(file).roots;
    }
    update_world_transforms(world);

    Json out;
    out["file"] = file.string();
    out["entities"] = world.entity_count();
    out["roots"] = Json::array();
    for (Entity r : roots) out["roots"].push_back(entity_json(world, assets, r));
    if (!bounds.empty()) out["bounds"] = {{"min", {bounds.min.x, bounds.min.y, bounds.min.z}}, {"max", {bounds.max.x, bounds.max.y, bounds.max.z}}};
    if (args.flag("json")) {
        std::cout << out.dump(2) << "\n";
        return 0;
    }
    std::cout << file.string() << ": " << world.entity_count() << " entities\n";
    for (const auto& r : out["roots"]) print_tree(r, 1);
    if (!bounds.empty()) std::cout << "bounds " << vec_text(bounds.min) << " to " << vec_text(bounds.max) << "\n";
    return 0;
}

}  // namespace cave
