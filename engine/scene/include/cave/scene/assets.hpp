#pragma once
// CPU-side assets shared by entities: meshes, materials, textures, skins, animation
// clips. Components refer to them by typed handles (indices into the store), so
// components stay small and plain, and the renderer uploads each asset once.
#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "cave/core/math.hpp"

namespace cave {

template <class Tag>
struct Handle {
    static constexpr std::uint32_t invalid = 0xFFFFFFFFu;
    std::uint32_t index = invalid;
    constexpr bool valid() const { return index != invalid; }
    friend constexpr bool operator==(Handle, Handle) = default;
};
using MeshHandle = Handle<struct MeshTag>;
using MaterialHandle = Handle<struct MaterialTag>;
using TextureHandle = Handle<struct TextureTag>;
using SkinHandle = Handle<struct SkinTag>;
using AnimationClipHandle = Handle<struct AnimationClipTag>;

enum class Topology { triangles, lines, points };

// One draw's worth of geometry. Attributes are separate arrays (empty when absent);
// indices may be empty for non-indexed geometry.
struct MeshPrimitive {
    std::vector<vec3> positions;
    std::vector<vec3> normals;
    std::vector<vec2> uvs;
    std::vector<vec4> colors;
    std::vector<glm::u16vec4> joints;
    std::vector<vec4> weights;
    std::vector<std::uint32_t> indices;
    Topology topology = Topology::triangles;
    MaterialHandle material;  // invalid: the default material
    Aabb bounds;

    std::size_t vertex_count() const { return positions.size(); }
    std::size_t triangle_count() const {
        if (topology != Topology::triangles) return 0;
        return (indices.empty() ? positions.size() : indices.size()) / 3;
    }
};

struct Mesh {
    std::string name;
    std::vector<MeshPrimitive> primitives;
    Aabb bounds;
    // Dynamic meshes change their vertices while drawn (CPU-deformed cloth, procedural
    // geometry); the renderer keeps a copy per frame in flight and re-uploads a copy when
    // `version` has moved on. Edit them through AssetStore::edit, which bumps the version.
    bool dynamic = false;
    std::uint64_t version = 0;
};

enum class AlphaMode { opaque, mask, blend };

struct Material {
    std::string name;
    vec4 base_color_factor{1.0f};
    TextureHandle base_color_texture;
    float metallic = 1.0f;  // glTF defaults
    float roughness = 1.0f;
    vec3 emissive{0.0f};
    AlphaMode alpha_mode = AlphaMode::opaque;
    float alpha_cutoff = 0.5f;
    bool double_sided = false;
    // Drawn after everything else and over it, without the depth test and the smoke: a sign
    // or a label that the scene must not hide (a CAVE's text board on its wall).
    bool on_top = false;
};

struct Texture {
    std::string name;
    int width = 0;
    int height = 0;
    std::vector<std::uint8_t> rgba;  // 8-bit RGBA, rows top to bottom
};

struct Skin {
    std::string name;
    std::vector<int> joint_nodes;  // node indices in the model it came from
    std::vector<mat4> inverse_bind_matrices;  // one per joint (identity when the file gives none)
};

enum class Interpolation { step, linear, cubic_spline };
enum class AnimationPath { translation, rotation, scale };

struct AnimationSampler {
    std::vector<float> times;  // strictly increasing seconds
    // vec3 values in xyz, quaternions as (x, y, z, w). For cubic_spline, three per key:
    // in-tangent, value, out-tangent (glTF order).
    std::vector<vec4> values;
    Interpolation interpolation = Interpolation::linear;
};

struct AnimationChannel {
    int sampler = 0;
    int target_node = 0;  // node index in the model it came from
    AnimationPath path = AnimationPath::translation;
};

struct AnimationClip {
    std::string name;
    std::vector<AnimationSampler> samplers;
    std::vector<AnimationChannel> channels;
    float duration = 0.0f;
};

class AssetStore {
public:
    MeshHandle add(Mesh mesh);
    MaterialHandle add(Material material);
    TextureHandle add(Texture texture);
    SkinHandle add(Skin skin);
    AnimationClipHandle add(AnimationClip clip);

    // Throw std::out_of_range for an invalid handle.
    const Mesh& get(MeshHandle h) const;
    // Write access to a dynamic mesh's data; bumps its version. Vertex and index counts
    // may not change (throws std::logic_error on a mesh that is not dynamic).
    Mesh& edit(MeshHandle h);
    const Material& get(MaterialHandle h) const;
    const Texture& get(TextureHandle h) const;
    const Skin& get(SkinHandle h) const;
    const AnimationClip& get(AnimationClipHandle h) const;

    std::size_t mesh_count() const { return meshes_.size(); }
    std::size_t material_count() const { return materials_.size(); }
    std::size_t texture_count() const { return textures_.size(); }

    // Models imported from files are cached by canonical path (see gltf_import.hpp).
    template <class Model>
    std::shared_ptr<const Model> find_cached(const std::filesystem::path& key) const {
        auto it = cache_.find(key.string());
        return it == cache_.end() ? nullptr : std::static_pointer_cast<const Model>(it->second);
    }
    void cache(const std::filesystem::path& key, std::shared_ptr<const void> model) { cache_[key.string()] = std::move(model); }

private:
    std::vector<Mesh> meshes_;
    std::vector<Material> materials_;
    std::vector<Texture> textures_;
    std::vector<Skin> skins_;
    std::vector<AnimationClip> clips_;
    std::map<std::string, std::shared_ptr<const void>> cache_;
};

// Recomputes a primitive's bounds from its positions.
void compute_bounds(MeshPrimitive& primitive);
void compute_bounds(Mesh& mesh);

}  // namespace cave
