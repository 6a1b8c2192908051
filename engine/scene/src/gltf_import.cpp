#include "cave/scene/gltf_import.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include <tiny_gltf.h>

#include "cave/core/log.hpp"
#include "cave/scene/transform.hpp"

namespace cave {

namespace {

std::string field(std::string_view array, std::size_t index) { return "/" + std::string(array) + "/" + std::to_string(index); }

// Reads typed data out of a validated tinygltf model, failing with the glTF path.
class GltfReader {
public:
    GltfReader(const tinygltf::Model& model, std::string file) : m_(model), file_(std::move(file)) {}

    [[noreturn]] void fail(const std::string& path, const std::string& problem) const { throw ConfigError(file_, path, problem); }

    template <class T>
    void check_index(int index, const std::vector<T>& v, const std::string& path, std::string_view what) const {
        if (index < 0 || static_cast<std::size_t>(index) >= v.size()) {
            fail(path, std::string(what) + " index " + std::to_string(index) + " out of range (" + std::to_string(v.size()) + " defined)");
        }
    }

    // Buffers themselves were checked by tinygltf (decoded data against byteLength); here
    // every view must lie inside its buffer.
    void validate_buffers() const {
        for (std::size_t i = 0; i < m_.bufferViews.size(); ++i) {
            const auto& v = m_.bufferViews[i];
            check_index(v.buffer, m_.buffers, field("bufferViews", i) + "/buffer", "buffer");
            const auto& buffer = m_.buffers[static_cast<std::size_t>(v.buffer)];
            if (v.byteOffset > buffer.data.size() || v.byteLength > buffer.data.size() - v.byteOffset) {
                fail(field("bufferViews", i), "byteOffset " + std::to_string(v.byteOffset) + " + byteLength " + std::to_string(v.byteLength) +
                                                  " exceeds buffer " + std::to_string(v.buffer) + " (" + std::to_string(buffer.data.size()) +
                                                  " bytes)");
            }
        }
    }

    // Reads an accessor as floats, N components per element. Integer components are
    // converted as glTF says: normalised ones to [0, 1] / [-1, 1], others as values.
    std::vector<float> floats(int index, int expected_components, const std::string& used_by) const {
        check_index(index, m_.accessors, used_by, "accessor");
        const std::string path = field("accessors", static_cast<std::size_t>(index));
        const auto& a = m_.accessors[static_cast<std::size_t>(index)];
        const int components = tinygltf::GetNumComponentsInType(static_cast<std::uint32_t>(a.type));
        if (components != expected_components) {
            fail(path, "has " + std::to_string(components) + " components per element, " + used_by + " needs " + std::to_string(expected_components));
        }
        const std::size_t n = static_cast<std::size_t>(components);
        std::vector<float> out(a.count * n, 0.0f);
        if (a.bufferView >= 0)
            read_elements(a, a.bufferView, a.byteOffset, a.count, path,
                          [&](std::size_t e, std::size_t c, double v) { out[e * n + c] = static_cast<float>(v); });
        if (a.sparse.isSparse) apply_sparse(a, path, [&](std::size_t e, std::size_t c, double v) { out[e * n + c] = static_cast<float>(v); });
        return out;
    }

    std::vector<std::uint32_t> indices(int index, std::size_t vertex_count, const std::string& used_by) const {
        check_index(index, m_.accessors, used_by, "accessor");
        const std::string path = field("accessors", static_cast<std::size_t>(index));
        const auto& a = m_.accessors[static_cast<std::size_t>(index)];
        if (a.type != TINYGLTF_TYPE_SCALAR) fail(path, "indices must be SCALAR");
        if (a.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE && a.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
            a.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT) {
            fail(path, "indices must be unsigned byte, short or int (componentType " + std::to_string(a.componentType) + ")");
        }
        std::vector<std::uint32_t> out(a.count, 0);
        auto store = [&](std::size_t e, std::size_t, double v) { out[e] = static_cast<std::uint32_t>(v); };
        if (a.bufferView >= 0) read_elements(a, a.bufferView, a.byteOffset, a.count, path, store);
        if (a.sparse.isSparse) apply_sparse(a, path, store);
        for (std::size_t i = 0; i < out.size(); ++i) {
            if (out[i] >= vertex_count) {
                fail(path, "index " + std::to_string(out[i]) + " at element " + std::to_string(i) + " is past the " + std::to_string(vertex_count) +
                               " vertices");
            }
        }
        return out;
    }

    const tinygltf::Model& model() const { return m_; }
    const std::string& file() const { return file_; }

private:
    static double read_component(const unsigned char* p, int type, bool normalized) {
        switch (type) {
            case TINYGLTF_COMPONENT_TYPE_BYTE: {
                std::int8_t v;
                std::memcpy(&v, p, 1);
                return normalized ? std::max(v / 127.0, -1.0) : v;
            }
            case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: {
                std::uint8_t v;
                std::memcpy(&v, p, 1);
                return normalized ? v / 255.0 : v;
            }
            case TINYGLTF_COMPONENT_TYPE_SHORT: {
                std::int16_t v;
                std::memcpy(&v, p, 2);
                return normalized ? std::max(v / 32767.0, -1.0) : v;
            }
            case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
                std::uint16_t v;
                std::memcpy(&v, p, 2);
                return normalized ? v / 65535.0 : v;
            }
            case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: {
                std::uint32_t v;
                std::memcpy(&v, p, 4);
                return v;
            }
            case TINYGLTF_COMPONENT_TYPE_FLOAT: {
                float v;
                std::memcpy(&v, p, 4);
                return static_cast<double>(v);
            }
            default: return 0.0;
        }
    }

    // Calls store(element, component, value) for `count` elements of accessor `a`'s
    // layout read from bufferView `view_index` at `offset`, after checking every byte
    // it will touch lies inside the view.
    template <class Store>
    void read_elements(const tinygltf::Accessor& a, int view_index, std::size_t offset, std::size_t count, const std::string& path, Store&& store,
                       int component_type = -1, int components = -1) const {
        if (component_type < 0) component_type = a.componentType;
        if (components < 0) components = tinygltf::GetNumComponentsInType(static_cast<std::uint32_t>(a.type));
        check_index(view_index, m_.bufferViews, path + "/bufferView", "bufferView");
        const auto& view = m_.bufferViews[static_cast<std::size_t>(view_index)];
        const int component_size = tinygltf::GetComponentSizeInBytes(static_cast<std::uint32_t>(component_type));
        if (component_size <= 0) fail(path, "unknown componentType " + std::to_string(component_type));
        if (components <= 0) fail(path, "unknown type");
        const std::size_t element_size = static_cast<std::size_t>(component_size) * static_cast<std::size_t>(components);
        const std::size_t stride = view.byteStride != 0 ? view.byteStride : element_size;
        if (stride < element_size)
            fail(path,
                 "bufferView byteStride " + std::to_string(stride) + " is smaller than an element (" + std::to_string(element_size) + " bytes)");
        if (count == 0) return;
        const std::size_t needed = offset + stride * (count - 1) + element_size;
        if (offset > view.byteLength || needed > view.byteLength) {
            fail(path, "needs " + std::to_string(needed) + " bytes (offset " + std::to_string(offset) + ", " + std::to_string(count) +
                           " elements of " + std::to_string(element_size) + " bytes, stride " + std::to_string(stride) + ") but bufferView " +
                           std::to_string(view_index) + " has " + std::to_string(view.byteLength));
        }
        const auto& buffer = m_.buffers[static_cast<std::size_t>(view.buffer)];
        const unsigned char* base = buffer.data.data() + view.byteOffset + offset;
        for (std::size_t e = 0; e < count; ++e) {
            for (std::size_t c = 0; c < static_cast<std::size_t>(components); ++c) {
                store(e, c, read_component(base + e * stride + c * static_cast<std::size_t>(component_size), component_type, a.normalized));
            }
        }
    }

    template <class Store>
    void apply_sparse(const tinygltf::Accessor& a, const std::string& path, Store&& store) const {
        const auto count = static_cast<std::size_t>(std::max(a.sparse.count, 0));
        std::vector<std::size_t> targets(count);
        read_elements(
            a, a.sparse.indices.bufferView, static_cast<std::size_t>(a.sparse.indices.byteOffset), count, path + "/sparse/indices",
            [&](std::size_t e, std::size_t, double v) { targets[e] = static_cast<std::size_t>(v); }, a.sparse.indices.componentType, 1);
        for (std::size_t t : targets) {
            if (t >= a.count)
                fail(path + "/sparse/indices", "index " + std::to_string(t) + " is past the accessor's " + std::to_string(a.count) + " elements");
        }
        read_elements(a, a.sparse.values.bufferView, static_cast<std::size_t>(a.sparse.values.byteOffset), count, path + "/sparse/values",
                      [&](std::size_t e, std::size_t c, double v) { store(targets[e], c, v); });
    }

    const tinygltf::Model& m_;
    std::string file_;
};

template <int N>
std::vector<glm::vec<N, float>> to_vectors(const std::vector<float>& flat) {
    std::vector<glm::vec<N, float>> out(flat.size() / N);
    for (std::size_t i = 0; i < out.size(); ++i) {
        for (int c = 0; c < N; ++c) out[i][c] = flat[i * N + static_cast<std::size_t>(c)];
    }
    return out;
}

Texture convert_image(const GltfReader& r, const tinygltf::Image& image, std::size_t index) {
    const std::string path = field("images", index);
    if (image.image.empty() || image.width <= 0 || image.height <= 0) r.fail(path, "image has no decoded pixels");
    if (image.bits != 8 && image.bits != 16) r.fail(path, "unsupported bit depth " + std::to_string(image.bits));
    const auto w = static_cast<std::size_t>(image.width), h = static_cast<std::size_t>(image.height);
    const auto comps = static_cast<std::size_t>(image.component);
    const std::size_t bytes = static_cast<std::size_t>(image.bits / 8);
    if (comps < 1 || comps > 4 || image.image.size() < w * h * comps * bytes) r.fail(path, "decoded image is shorter than its size");
    Texture t;
    t.name = image.name;
    t.width = image.width;
    t.height = image.height;
    t.rgba.resize(w * h * 4);
    for (std::size_t p = 0; p < w * h; ++p) {
        std::uint8_t c[4] = {0, 0, 0, 255};
        for (std::size_t k = 0; k < comps; ++k) c[k] = image.image[(p * comps + k) * bytes + (bytes - 1)];  // 16-bit: high byte (little endian)
        if (comps == 1) c[1] = c[2] = c[0];
        if (comps == 2) {
            c[3] = c[1];
            c[1] = c[2] = c[0];
        }
        std::memcpy(&t.rgba[p * 4], c, 4);
    }
    return t;
}

MeshPrimitive convert_primitive(const GltfReader& r, const tinygltf::Primitive& p, const std::string& path,
                                const std::vector<MaterialHandle>& materials) {
    MeshPrimitive out;
    switch (p.mode) {
        case TINYGLTF_MODE_TRIANGLES: out.topology = Topology::triangles; break;
        case TINYGLTF_MODE_LINE: out.topology = Topology::lines; break;
        case TINYGLTF_MODE_POINTS: out.topology = Topology::points; break;
        default: r.fail(path + "/mode", "primitive mode " + std::to_string(p.mode) + " is not supported (triangles, lines, points)");
    }
    auto attribute = [&](const char* name) -> int {
        auto it = p.attributes.find(name);
        return it == p.attributes.end() ? -1 : it->second;
    };
    const int position = attribute("POSITION");
    if (position < 0) r.fail(path + "/attributes", "primitive has no POSITION");
    const std::string attr_path = path + "/attributes/";
    out.positions = to_vectors<3>(r.floats(position, 3, attr_path + "POSITION"));
    const std::size_t n = out.positions.size();
    auto same_count = [&](std::size_t got, const char* name) {
        if (got != n) r.fail(attr_path + name, std::string(name) + " has " + std::to_string(got) + " elements, POSITION has " + std::to_string(n));
    };
    if (int a = attribute("NORMAL"); a >= 0) {
        out.normals = to_vectors<3>(r.floats(a, 3, attr_path + "NORMAL"));
        same_count(out.normals.size(), "NORMAL");
    }
    if (int a = attribute("TEXCOORD_0"); a >= 0) {
        out.uvs = to_vectors<2>(r.floats(a, 2, attr_path + "TEXCOORD_0"));
        same_count(out.uvs.size(), "TEXCOORD_0");
    }
    if (int a = attribute("COLOR_0"); a >= 0) {
        r.check_index(a, r.model().accessors, attr_path + "COLOR_0", "accessor");
        const auto& acc = r.model().accessors[static_cast<std::size_t>(a)];
        const int comps = tinygltf::GetNumComponentsInType(static_cast<std::uint32_t>(acc.type));
        if (comps == 3) {
            for (vec3 c : to_vectors<3>(r.floats(a, 3, attr_path + "COLOR_0"))) out.colors.emplace_back(c, 1.0f);
        } else {
            out.colors = to_vectors<4>(r.floats(a, 4, attr_path + "COLOR_0"));
        }
        same_count(out.colors.size(), "COLOR_0");
    }
    if (int a = attribute("JOINTS_0"); a >= 0) {
        for (vec4 j : to_vectors<4>(r.floats(a, 4, attr_path + "JOINTS_0"))) out.joints.emplace_back(glm::u16vec4(j));
        same_count(out.joints.size(), "JOINTS_0");
    }
    if (int a = attribute("WEIGHTS_0"); a >= 0) {
        out.weights = to_vectors<4>(r.floats(a, 4, attr_path + "WEIGHTS_0"));
        same_count(out.weights.size(), "WEIGHTS_0");
    }
    if (p.indices >= 0) out.indices = r.indices(p.indices, n, path + "/indices");
    if (p.material >= 0) {
        r.check_index(p.material, materials, path + "/material", "material");
        out.material = materials[static_cast<std::size_t>(p.material)];
    }
    compute_bounds(out);
    return out;
}

AnimationClip convert_animation(const GltfReader& r, const tinygltf::Animation& anim, std::size_t index, std::vector<std::string>& warnings) {
    const std::string path = field("animations", index);
    AnimationClip clip;
    clip.name = anim.name.empty() ? "animation " + std::to_string(index) : anim.name;
    for (std::size_t s = 0; s < anim.samplers.size(); ++s) {
        const auto& in = anim.samplers[s];
        const std::string spath = path + "/samplers/" + std::to_string(s);
        AnimationSampler sampler;
        if (in.interpolation == "STEP") sampler.interpolation = Interpolation::step;
        else if (in.interpolation == "CUBICSPLINE") sampler.interpolation = Interpolation::cubic_spline;
        else if (in.interpolation == "LINEAR" || in.interpolation.empty()) sampler.interpolation = Interpolation::linear;
        else r.fail(spath + "/interpolation", "unknown interpolation \"" + in.interpolation + "\"");
        sampler.times = r.floats(in.input, 1, spath + "/input");
        for (std::size_t k = 1; k < sampler.times.size(); ++k) {
            if (!(sampler.times[k] > sampler.times[k - 1]))
                r.fail(spath + "/input", "key times must increase strictly (key " + std::to_string(k) + ")");
        }
        if (!sampler.times.empty()) clip.duration = std::max(clip.duration, sampler.times.back());
        clip.samplers.push_back(std::move(sampler));
    }
    for (std::size_t c = 0; c < anim.channels.size(); ++c) {
        const auto& in = anim.channels[c];
        const std::string cpath = path + "/channels/" + std::to_string(c);
        AnimationChannel channel;
        if (in.target_path == "translation") channel.path = AnimationPath::translation;
        else if (in.target_path == "rotation") channel.path = AnimationPath::rotation;
        else if (in.target_path == "scale") channel.path = AnimationPath::scale;
        else {
            warnings.push_back(cpath + ": target path \"" + in.target_path + "\" is not supported; channel ignored");
            continue;
        }
        r.check_index(in.sampler, anim.samplers, cpath + "/sampler", "sampler");
        r.check_index(in.target_node, r.model().nodes, cpath + "/target/node", "node");
        channel.sampler = in.sampler;
        channel.target_node = in.target_node;
        auto& sampler = clip.samplers[static_cast<std::size_t>(in.sampler)];
        if (sampler.values.empty()) {
            const int comps = channel.path == AnimationPath::rotation ? 4 : 3;
            const auto& ts = anim.samplers[static_cast<std::size_t>(in.sampler)];
            const auto flat = r.floats(ts.output, comps, cpath + " sampler output");
            for (std::size_t i = 0; i + static_cast<std::size_t>(comps) <= flat.size(); i += static_cast<std::size_t>(comps)) {
                sampler.values.emplace_back(flat[i], flat[i + 1], flat[i + 2], comps == 4 ? flat[i + 3] : 0.0f);
            }
            const std::size_t expected = sampler.times.size() * (sampler.interpolation == Interpolation::cubic_spline ? 3 : 1);
            if (sampler.values.size() != expected) {
                r.fail(path + "/samplers/" + std::to_string(in.sampler) + "/output", "has " + std::to_string(sampler.values.size()) + " values, " +
                                                                                         std::to_string(expected) + " expected for " +
                                                                                         std::to_string(sampler.times.size()) + " keys");
            }
        }
        clip.channels.push_back(channel);
    }
    return clip;
}

Camera convert_camera(const GltfReader& r, const tinygltf::Camera& c, std::size_t index) {
    Camera cam;
    if (c.type == "perspective") {
        cam.projection = Camera::Projection::perspective;
        cam.yfov = static_cast<float>(c.perspective.yfov);
        cam.aspect = static_cast<float>(c.perspective.aspectRatio);
        cam.znear = static_cast<float>(c.perspective.znear);
        cam.zfar = static_cast<float>(c.perspective.zfar);  // 0: infinite, as glTF's missing zfar
        if (!(cam.yfov > 0.0f) || !(cam.znear > 0.0f)) r.fail(field("cameras", index) + "/perspective", "yfov and znear must be positive");
    } else if (c.type == "orthographic") {
        cam.projection = Camera::Projection::orthographic;
        cam.xmag = static_cast<float>(c.orthographic.xmag);
        cam.ymag = static_cast<float>(c.orthographic.ymag);
        cam.znear = static_cast<float>(c.orthographic.znear);
        cam.zfar = static_cast<float>(c.orthographic.zfar);
        if (!(cam.zfar > cam.znear)) r.fail(field("cameras", index) + "/orthographic", "zfar must be greater than znear");
    } else {
        r.fail(field("cameras", index) + "/type", "unknown camera type \"" + c.type + "\"");
    }
    return cam;
}

}  // namespace

int GltfModel::find_node(const std::string& name) const {
    for (std::size_t i = 0; i < nodes.size(); ++i) {
        if (nodes[i].name == name) return static_cast<int>(i);
    }
    return -1;
}

mat4 GltfModel::node_matrix(int node) const {
    mat4 m(1.0f);
    for (int n = node; n >= 0; n = nodes[static_cast<std::size_t>(n)].parent) {
        const auto& nd = nodes[static_cast<std::size_t>(n)];
        mat4 local = glm::translate(mat4(1.0f), nd.translation) * glm::mat4_cast(nd.rotation) * glm::scale(mat4(1.0f), nd.scale);
        m = local * m;
    }
    return m;
}

namespace {

// A material; its base colour texture one of the images already converted.
Material convert_material(const GltfReader& r, const tinygltf::Model& m, std::size_t i, const std::vector<TextureHandle>& textures) {
    const auto& in = m.materials[i];
    Material mat;
    mat.name = in.name;
    const auto& pbr = in.pbrMetallicRoughness;
    if (pbr.baseColorFactor.size() == 4) {
        mat.base_color_factor = vec4(static_cast<float>(pbr.baseColorFactor[0]), static_cast<float>(pbr.baseColorFactor[1]),
                                     static_cast<float>(pbr.baseColorFactor[2]), static_cast<float>(pbr.baseColorFactor[3]));
    }
    if (pbr.baseColorTexture.index >= 0) {
        const std::string tpath = field("materials", i) + "/pbrMetallicRoughness/baseColorTexture/index";
        r.check_index(pbr.baseColorTexture.index, m.textures, tpath, "texture");
        const int source = m.textures[static_cast<std::size_t>(pbr.baseColorTexture.index)].source;
        r.check_index(source, textures, field("textures", static_cast<std::size_t>(pbr.baseColorTexture.index)) + "/source", "image");
        mat.base_color_texture = textures[static_cast<std::size_t>(source)];
    }
    mat.metallic = static_cast<float>(pbr.metallicFactor);
    mat.roughness = static_cast<float>(pbr.roughnessFactor);
    if (in.emissiveFactor.size() == 3) {
        mat.emissive =
            vec3(static_cast<float>(in.emissiveFactor[0]), static_cast<float>(in.emissiveFactor[1]), static_cast<float>(in.emissiveFactor[2]));
    }
    mat.alpha_mode = in.alphaMode == "BLEND" ? AlphaMode::blend : in.alphaMode == "MASK" ? AlphaMode::mask : AlphaMode::opaque;
    mat.alpha_cutoff = static_cast<float>(in.alphaCutoff);
    mat.double_sided = in.doubleSided;
    return mat;
}

// Nodes: TRS or matrix, and a strict tree (each node has at most one parent).
void convert_nodes(const GltfReader& r, const tinygltf::Model& m, GltfModel& model) {
    model.nodes.resize(m.nodes.size());
    for (std::size_t i = 0; i < m.nodes.size(); ++i) {
        const auto& in = m.nodes[i];
        const std::string npath = field("nodes", i);
        GltfNode& node = model.nodes[i];
        node.name = in.name.empty() ? "node " + std::to_string(i) : in.name;
        if (in.matrix.size() == 16) {
            mat4 mat;
            for (int k = 0; k < 16; ++k) mat[k / 4][k % 4] = static_cast<float>(in.matrix[static_cast<std::size_t>(k)]);
            Transform t;
            try {
                t.set_local_matrix(mat);
            } catch (const std::invalid_argument&) {
                r.fail(npath + "/matrix", "matrix cannot be decomposed into translation, rotation and scale");
            }
            node.translation = t.position();
            node.rotation = t.rotation();
            node.scale = t.scale();
        } else {
            if (in.translation.size() == 3)
                node.translation =
                    vec3(static_cast<float>(in.translation[0]), static_cast<float>(in.translation[1]), static_cast<float>(in.translation[2]));
            if (in.rotation.size() == 4) {
                const quat q(static_cast<float>(in.rotation[3]), static_cast<float>(in.rotation[0]), static_cast<float>(in.rotation[1]),
                             static_cast<float>(in.rotation[2]));
                if (glm::length(q) < 1e-6f) r.fail(npath + "/rotation", "rotation quaternion is zero");
                node.rotation = glm::normalize(q);
            }
            if (in.scale.size() == 3)
                node.scale = vec3(static_cast<float>(in.scale[0]), static_cast<float>(in.scale[1]), static_cast<float>(in.scale[2]));
        }
        if (in.mesh >= 0) {
            r.check_index(in.mesh, model.meshes, npath + "/mesh", "mesh");
            node.mesh = in.mesh;
        }
        if (in.camera >= 0) {
            r.check_index(in.camera, model.cameras, npath + "/camera", "camera");
            node.camera = in.camera;
        }
        if (in.skin >= 0) {
            r.check_index(in.skin, m.skins, npath + "/skin", "skin");
            node.skin = in.skin;
        }
        for (std::size_t c = 0; c < in.children.size(); ++c) {
            const int child = in.children[c];
            r.check_index(child, m.nodes, npath + "/children/" + std::to_string(c), "node");
            if (static_cast<std::size_t>(child) == i || model.nodes[static_cast<std::size_t>(child)].parent >= 0) {
                r.fail(npath + "/children/" + std::to_string(c), "node " + std::to_string(child) + " already has a parent (nodes must form a tree)");
            }
            model.nodes[static_cast<std::size_t>(child)].parent = static_cast<int>(i);
            node.children.push_back(child);
        }
    }
    // A child listed before its parent's own parent link can still form a cycle; walk up.
    for (std::size_t i = 0; i < model.nodes.size(); ++i) {
        std::size_t steps = 0;
        for (int n = model.nodes[i].parent; n >= 0; n = model.nodes[static_cast<std::size_t>(n)].parent) {
            if (++steps > model.nodes.size()) r.fail(field("nodes", i), "node hierarchy has a cycle");
        }
    }
}

Skin convert_skin(const GltfReader& r, const tinygltf::Model& m, std::size_t i) {
    const auto& in = m.skins[i];
    const std::string spath = field("skins", i);
    Skin skin;
    skin.name = in.name;
    for (std::size_t j = 0; j < in.joints.size(); ++j) {
        r.check_index(in.joints[j], m.nodes, spath + "/joints/" + std::to_string(j), "node");
        skin.joint_nodes.push_back(in.joints[j]);
    }
    if (in.inverseBindMatrices >= 0) {
        const auto flat = r.floats(in.inverseBindMatrices, 16, spath + "/inverseBindMatrices");
        if (flat.size() / 16 < skin.joint_nodes.size()) r.fail(spath + "/inverseBindMatrices", "fewer matrices than joints");
        for (std::size_t j = 0; j < skin.joint_nodes.size(); ++j) skin.inverse_bind_matrices.push_back(glm::make_mat4(&flat[j * 16]));
    } else {
        skin.inverse_bind_matrices.assign(skin.joint_nodes.size(), mat4(1.0f));
    }
    return skin;
}

}  // namespace

GltfModel import_gltf(const std::filesystem::path& path, AssetStore& assets) {
    const std::string file = path.string();
    if (!std::filesystem::exists(path)) throw ConfigError(file, "", "file not found");
    tinygltf::TinyGLTF loader;
    tinygltf::Model m;
    std::string err, warn;
    std::string ext = path.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    const bool ok = ext == ".glb" ? loader.LoadBinaryFromFile(&m, &err, &warn, file) : loader.LoadASCIIFromFile(&m, &err, &warn, file);
    if (!ok) {
        while (!err.empty() && (err.back() == '\n' || err.back() == ' ')) err.pop_back();
        throw ConfigError(file, "", "not a valid glTF file: " + (err.empty() ? std::string("unknown error") : err));
    }

    GltfReader r(m, file);
    r.validate_buffers();
    GltfModel model;
    model.file = file;
    if (!warn.empty()) model.warnings.push_back(warn);

    for (std::size_t i = 0; i < m.images.size(); ++i) model.textures.push_back(assets.add(convert_image(r, m.images[i], i)));

    for (std::size_t i = 0; i < m.materials.size(); ++i) model.materials.push_back(assets.add(convert_material(r, m, i, model.textures)));

    for (std::size_t i = 0; i < m.meshes.size(); ++i) {
        Mesh mesh;
        mesh.name = m.meshes[i].name.empty() ? "mesh " + std::to_string(i) : m.meshes[i].name;
        for (std::size_t p = 0; p < m.meshes[i].primitives.size(); ++p) {
            mesh.primitives.push_back(
                convert_primitive(r, m.meshes[i].primitives[p], field("meshes", i) + "/primitives/" + std::to_string(p), model.materials));
            mesh.bounds.add(mesh.primitives.back().bounds);
        }
        model.meshes.push_back(assets.add(std::move(mesh)));
    }

    for (std::size_t i = 0; i < m.cameras.size(); ++i) {
        model.cameras.push_back(convert_camera(r, m.cameras[i], i));
        model.camera_names.push_back(m.cameras[i].name);
    }

    convert_nodes(r, m, model);

    for (std::size_t i = 0; i < m.skins.size(); ++i) {
        Skin skin = convert_skin(r, m, i);
        model.skin_joints.push_back(skin.joint_nodes);
        model.skins.push_back(assets.add(std::move(skin)));
    }

    for (std::size_t i = 0; i < m.animations.size(); ++i)
        model.animations.push_back(assets.add(convert_animation(r, m.animations[i], i, model.warnings)));

    // The scene to instantiate: the default one, else the first, else every root node.
    if (!m.scenes.empty()) {
        const int scene = m.defaultScene >= 0 ? m.defaultScene : 0;
        r.check_index(scene, m.scenes, "/scene", "scene");
        const auto& nodes = m.scenes[static_cast<std::size_t>(scene)].nodes;
        for (std::size_t k = 0; k < nodes.size(); ++k) {
            r.check_index(nodes[k], m.nodes, field("scenes", static_cast<std::size_t>(scene)) + "/nodes/" + std::to_string(k), "node");
            model.scene_roots.push_back(nodes[k]);
        }
    } else {
        for (std::size_t i = 0; i < model.nodes.size(); ++i) {
            if (model.nodes[i].parent < 0) model.scene_roots.push_back(static_cast<int>(i));
        }
    }

    // Bounds of everything the scene draws, in root space.
    std::vector<int> stack(model.scene_roots.begin(), model.scene_roots.end());
    while (!stack.empty()) {
        const int n = stack.back();
        stack.pop_back();
        const auto& node = model.nodes[static_cast<std::size_t>(n)];
        if (node.mesh >= 0) model.bounds.add(assets.get(model.meshes[static_cast<std::size_t>(node.mesh)]).bounds.transformed(model.node_matrix(n)));
        stack.insert(stack.end(), node.children.begin(), node.children.end());
    }
    for (const auto& w : model.warnings) log_warn("gltf", "{}: {}", file, w);
    return model;
}

std::shared_ptr<const GltfModel> load_gltf_cached(const std::filesystem::path& path, AssetStore& assets) {
    std::error_code ec;
    auto key = std::filesystem::weakly_canonical(path, ec);
    if (ec) key = path;
    if (auto cached = assets.find_cached<GltfModel>(key)) return cached;
    auto model = std::make_shared<const GltfModel>(import_gltf(path, assets));
    assets.cache(key, model);
    return model;
}

GltfInstance instantiate_gltf(World& world, const GltfModel& model, Entity parent) {
    GltfInstance inst;
    inst.node_entities.assign(model.nodes.size(), null_entity);
    struct Pending {
        int node;
        Entity parent;
    };
    std::vector<Pending> stack;
    // Depth-first, children in file order (the stack is filled in reverse).
    for (auto it = model.scene_roots.rbegin(); it != model.scene_roots.rend(); ++it) stack.push_back({*it, parent});
    std::vector<int> skinned_nodes;
    while (!stack.empty()) {
        const Pending item = stack.back();
        stack.pop_back();
        const GltfNode& node = model.nodes[static_cast<std::size_t>(item.node)];
        const Entity e = world.create();
        inst.node_entities[static_cast<std::size_t>(item.node)] = e;
        world.add<Name>(e, node.name);
        world.add<Transform>(e, node.translation, node.rotation, node.scale);
        if (!item.parent.is_null()) set_parent(world, e, item.parent);
        if (item.parent == parent) inst.roots.push_back(e);
        if (node.mesh >= 0) world.add<MeshRenderer>(e, MeshRenderer{model.meshes[static_cast<std::size_t>(node.mesh)], {}, true});
        if (node.camera >= 0) world.add<Camera>(e, model.cameras[static_cast<std::size_t>(node.camera)]);
        if (node.skin >= 0) skinned_nodes.push_back(item.node);
        for (auto it = node.children.rbegin(); it != node.children.rend(); ++it) stack.push_back({*it, e});
    }
    for (int n : skinned_nodes) {
        const GltfNode& node = model.nodes[static_cast<std::size_t>(n)];
        SkinnedMesh skinned;
        skinned.skin = model.skins[static_cast<std::size_t>(node.skin)];
        // Joints outside the instantiated scene stay null; skinning treats them as identity.
        for (int joint : model.skin_joints[static_cast<std::size_t>(node.skin)]) {
            skinned.joints.push_back(inst.node_entities[static_cast<std::size_t>(joint)]);
        }
        world.add<SkinnedMesh>(inst.node_entities[static_cast<std::size_t>(n)], std::move(skinned));
    }
    return inst;
}

Animator& add_animator(World& world, Entity holder, const GltfModel& model, const GltfInstance& instance, std::size_t clip) {
    if (clip >= model.animations.size()) {
        throw std::out_of_range(model.file + ": animation " + std::to_string(clip) + " does not exist (" + std::to_string(model.animations.size()) +
                                " in the file)");
    }
    Animator a;
    a.clip = model.animations[clip];
    a.node_entities = instance.node_entities;
    return world.add<Animator>(holder, std::move(a));
}

}  // namespace cave
