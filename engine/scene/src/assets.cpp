#include "cave/scene/assets.hpp"

#include <stdexcept>
#include <string>

namespace cave {

namespace {
template <class T, class H>
H push(std::vector<T>& v, T value) {
    v.push_back(std::move(value));
    return H{static_cast<std::uint32_t>(v.size() - 1)};
}
template <class T, class H>
const T& at(const std::vector<T>& v, H h, const char* kind) {
    if (!h.valid() || h.index >= v.size()) {
        throw std::out_of_range(std::string("AssetStore: invalid ") + kind + " handle " + std::to_string(h.index));
    }
    return v[h.index];
}
}  // namespace

MeshHandle AssetStore::add(Mesh mesh) { return push<Mesh, MeshHandle>(meshes_, std::move(mesh)); }
MaterialHandle AssetStore::add(Material material) { return push<Material, MaterialHandle>(materials_, std::move(material)); }
TextureHandle AssetStore::add(Texture texture) { return push<Texture, TextureHandle>(textures_, std::move(texture)); }
SkinHandle AssetStore::add(Skin skin) { return push<Skin, SkinHandle>(skins_, std::move(skin)); }
AnimationClipHandle AssetStore::add(AnimationClip clip) { return push<AnimationClip, AnimationClipHandle>(clips_, std::move(clip)); }

const Mesh& AssetStore::get(MeshHandle h) const { return at(meshes_, h, "mesh"); }
Mesh& AssetStore::edit(MeshHandle h) {
    Mesh& mesh = const_cast<Mesh&>(at(meshes_, h, "mesh"));
    if (!mesh.dynamic) throw std::logic_error("AssetStore::edit: mesh \"" + mesh.name + "\" is not dynamic");
    ++mesh.version;
    return mesh;
}

const Material& AssetStore::get(MaterialHandle h) const { return at(materials_, h, "material"); }
const Texture& AssetStore::get(TextureHandle h) const { return at(textures_, h, "texture"); }
const Skin& AssetStore::get(SkinHandle h) const { return at(skins_, h, "skin"); }
const AnimationClip& AssetStore::get(AnimationClipHandle h) const { return at(clips_, h, "animation clip"); }

void compute_bounds(MeshPrimitive& primitive) {
    primitive.bounds = Aabb{};
    for (const vec3& p : primitive.positions) primitive.bounds.add(p);
}

void compute_bounds(Mesh& mesh) {
    mesh.bounds = Aabb{};
    for (auto& p : mesh.primitives) {
        compute_bounds(p);
        mesh.bounds.add(p.bounds);
    }
}

}  // namespace cave
