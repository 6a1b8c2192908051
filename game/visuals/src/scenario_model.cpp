#include "cave/visuals/scenario_model.hpp"

#include <cstring>
#include <map>
#include <stdexcept>
#include <tuple>

#include <tiny_gltf.h>

#include "cave/visuals/building_geometry.hpp"
#include "cave/scene/primitives.hpp"

namespace cave {

namespace {

template <class T>
void append(std::vector<unsigned char>& bytes, const std::vector<T>& values) {
    const std::size_t at = bytes.size();
    bytes.resize(at + values.size() * sizeof(T));
    std::memcpy(bytes.data() + at, values.data(), values.size() * sizeof(T));
}

int add_view_and_accessor(tinygltf::Model& m, std::size_t offset, std::size_t length, int target, int component, int type, std::size_t count,
                          std::vector<double> min = {}, std::vector<double> max = {}) {
    tinygltf::BufferView view;
    view.buffer = 0;
    view.byteOffset = offset;
    view.byteLength = length;
    view.target = target;
    m.bufferViews.push_back(view);
    tinygltf::Accessor a;
    a.bufferView = static_cast<int>(m.bufferViews.size() - 1);
    a.componentType = component;
    a.type = type;
    a.count = count;
    a.minValues = std::move(min);
    a.maxValues = std::move(max);
    m.accessors.push_back(a);
    return static_cast<int>(m.accessors.size() - 1);
}

}  // namespace

void write_scenario_model(const training::Scenario& scenario, const std::filesystem::path& file) {
    const training::Building building(scenario);
    const MeshPrimitive cube = make_cube(1.0f);
    tinygltf::Model m;
    m.asset.version = "2.0";
    m.asset.generator = "cave make-models";
    tinygltf::Buffer buffer;
    append(buffer.data, cube.positions);
    const std::size_t normals_at = buffer.data.size();
    append(buffer.data, cube.normals);
    const std::size_t indices_at = buffer.data.size();
    std::vector<std::uint16_t> indices(cube.indices.begin(), cube.indices.end());
    append(buffer.data, indices);
    while (buffer.data.size() % 4) buffer.data.push_back(0);
    m.buffers.push_back(buffer);
    const int positions = add_view_and_accessor(m, 0, normals_at, TINYGLTF_TARGET_ARRAY_BUFFER, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3,
                                                cube.positions.size(), {-0.5, -0.5, -0.5}, {0.5, 0.5, 0.5});
    const int normals = add_view_and_accessor(m, normals_at, indices_at - normals_at, TINYGLTF_TARGET_ARRAY_BUFFER, TINYGLTF_COMPONENT_TYPE_FLOAT,
                                              TINYGLTF_TYPE_VEC3, cube.normals.size());
    const int index_accessor = add_view_and_accessor(m, indices_at, indices.size() * sizeof(std::uint16_t), TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER,
                                                     TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT, TINYGLTF_TYPE_SCALAR, indices.size());

    // A material (and a mesh using it) per colour.
    std::map<std::tuple<float, float, float>, int> mesh_of_colour;
    tinygltf::Scene scene;
    scene.name = scenario.title;
    for (const BuildingPart& part : building_parts(building)) {
        const auto key = std::make_tuple(part.color.r, part.color.g, part.color.b);
        auto it = mesh_of_colour.find(key);
        if (it == mesh_of_colour.end()) {
            tinygltf::Material mat;
            mat.name = "colour " + std::to_string(mesh_of_colour.size());
            mat.pbrMetallicRoughness.baseColorFactor = {part.color.r, part.color.g, part.color.b, 1.0};
            mat.pbrMetallicRoughness.metallicFactor = 0.0;
            mat.pbrMetallicRoughness.roughnessFactor = 0.85;
            m.materials.push_back(mat);
            tinygltf::Primitive prim;
            prim.attributes["POSITION"] = positions;
            prim.attributes["NORMAL"] = normals;
            prim.indices = index_accessor;
            prim.material = static_cast<int>(m.materials.size() - 1);
            prim.mode = TINYGLTF_MODE_TRIANGLES;
            tinygltf::Mesh mesh;
            mesh.name = mat.name;
            mesh.primitives.push_back(prim);
            m.meshes.push_back(mesh);
            it = mesh_of_colour.emplace(key, static_cast<int>(m.meshes.size() - 1)).first;
        }
        tinygltf::Node node;
        node.name = part.name;
        node.mesh = it->second;
        const float* f = glm::value_ptr(part.matrix);
        node.matrix.assign(f, f + 16);
        m.nodes.push_back(node);
        scene.nodes.push_back(static_cast<int>(m.nodes.size() - 1));
    }
    m.scenes.push_back(scene);
    m.defaultScene = 0;
    std::error_code ec;
    std::filesystem::create_directories(file.parent_path(), ec);
    tinygltf::TinyGLTF writer;
    if (!writer.WriteGltfSceneToFile(&m, file.string(), true, true, false, file.extension() == ".glb"))
        throw std::runtime_error("cannot write " + file.string());
}

}  // namespace cave
