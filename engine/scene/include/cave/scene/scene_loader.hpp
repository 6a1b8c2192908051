#pragma once
// Scenes as JSON files (content/scenes/*.json); the format is in docs/scene-format.md.
// A scene lists entities with Unity-like components, may nest children, instantiate
// prefabs with overrides, and pull in glTF models by path (relative to the scene file).
// Loading is all or nothing: on any error the entities created so far are destroyed
// and a ConfigError names the file and the JSON path of the bad field.
#include <filesystem>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "cave/core/config.hpp"
#include "cave/ecs/world.hpp"
#include "cave/scene/assets.hpp"
#include "cave/scene/behaviour.hpp"

namespace cave {

struct LoadedScene {
    std::string name;
    std::string file;
    std::vector<Entity> roots;  // top-level entities, in file order
    std::vector<Entity> entities;  // every entity created, parents first
    std::vector<std::filesystem::path> prefab_files;  // the prefab files it instantiated (canonical paths)
};

// Components that modules above the scene define (a soft body, ...), read from an entity's
// JSON under their own key: reader(world, assets, entity, value, base_dir) runs after the
// entity's built-in components (its transform and parent are set) and before its children;
// it adds components to that entity only (loading stays all or nothing) and throws
// ConfigError through `value` on bad input. Keys not registered are unknown fields.
class ComponentReaders {
public:
    using Reader = std::function<void(World&, AssetStore&, Entity, const ConfigNode& value, const std::filesystem::path& base_dir)>;

    void add(std::string key, Reader reader) { readers_[std::move(key)] = std::move(reader); }
    const std::map<std::string, Reader>& readers() const { return readers_; }

private:
    std::map<std::string, Reader> readers_;  // by key: run in key order, whatever the file's order
};

class SceneLoader {
public:
    SceneLoader(World& world, AssetStore& assets, const BehaviourRegistry& behaviours, const ComponentReaders* components = nullptr)
        : world_(world), assets_(assets), behaviours_(behaviours), components_(components) {}

    LoadedScene load_file(const std::filesystem::path& path);
    // `base_dir` resolves relative paths (models, prefab files) in the document.
    LoadedScene load(const JsonDocument& doc, const std::filesystem::path& base_dir);

    // Instantiates one entity description (the same JSON an entry of "entities" holds).
    Entity instantiate(const ConfigNode& entity, const std::filesystem::path& base_dir, Entity parent = null_entity);

private:
    struct Context;
    Entity build_entity(Context& ctx, const ConfigNode& node, Entity parent, int prefab_depth);
    MeshHandle primitive_mesh(const ConfigNode& node, const std::string& name);

    World& world_;
    AssetStore& assets_;
    const BehaviourRegistry& behaviours_;
    const ComponentReaders* components_;
};

// The material fields a scene gives a mesh_renderer (name, base_color, metallic, roughness,
// emissive, double_sided, alpha_mode), for component readers that make their own meshes.
Material read_scene_material(const ConfigNode& node);

}  // namespace cave
