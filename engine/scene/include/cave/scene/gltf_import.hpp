#pragma once
// glTF 2.0 import (.gltf with embedded or external buffers, and .glb) through tinygltf.
//
// import_gltf() turns a file into engine assets (meshes, materials, textures, skins,
// animation clips) plus a node list; instantiate_gltf() creates entities for the nodes.
// Every accessor, view and index is checked against the data it points into: a bad file
// is a ConfigError naming the file and the glTF field (e.g. "/accessors/2"), never a
// read out of bounds.
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "cave/core/config.hpp"
#include "cave/ecs/world.hpp"
#include "cave/scene/assets.hpp"
#include "cave/scene/components.hpp"

namespace cave {

struct GltfNode {
    std::string name;
    vec3 translation{0.0f};
    quat rotation{1.0f, 0.0f, 0.0f, 0.0f};
    vec3 scale{1.0f};
    int parent = -1;
    std::vector<int> children;
    int mesh = -1;  // index into GltfModel::meshes
    int camera = -1;  // index into GltfModel::cameras
    int skin = -1;  // index into GltfModel::skins
};

struct GltfModel {
    std::string file;
    std::vector<GltfNode> nodes;
    std::vector<int> scene_roots;  // nodes of the default scene (or scene 0, or all roots)
    std::vector<MeshHandle> meshes;
    std::vector<MaterialHandle> materials;
    std::vector<TextureHandle> textures;
    std::vector<SkinHandle> skins;
    std::vector<std::vector<int>> skin_joints;  // per skin: joint node indices
    std::vector<AnimationClipHandle> animations;
    std::vector<Camera> cameras;
    std::vector<std::string> camera_names;
    Aabb bounds;  // of the scene's meshes, in the model's root space
    std::vector<std::string> warnings;

    int find_node(const std::string& name) const;
    // World matrix of a node inside the model (root space), from the node TRS chain.
    mat4 node_matrix(int node) const;
};

// Throws ConfigError on a missing file, malformed JSON or invalid glTF.
GltfModel import_gltf(const std::filesystem::path& path, AssetStore& assets);

// import_gltf once per canonical path; later calls return the same model.
std::shared_ptr<const GltfModel> load_gltf_cached(const std::filesystem::path& path, AssetStore& assets);

struct GltfInstance {
    std::vector<Entity> roots;
    std::vector<Entity> node_entities;  // node index -> entity (null for nodes outside the scene)
};

// Creates an entity per scene node with Name, Transform and, where the node has them,
// MeshRenderer, Camera and SkinnedMesh; scene roots become children of `parent`
// (or roots when parent is null).
GltfInstance instantiate_gltf(World& world, const GltfModel& model, Entity parent = null_entity);

// Adds an Animator that plays model.animations[clip] on the instance.
Animator& add_animator(World& world, Entity holder, const GltfModel& model, const GltfInstance& instance, std::size_t clip = 0);

}  // namespace cave
