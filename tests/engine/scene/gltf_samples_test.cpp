// The Khronos glTF 2.0 sample files in shared/data/gltf, checked against values read
// from the files themselves (accessor min/max, node TRS, camera parameters, keys).
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "cave/scene/animation.hpp"
#include "cave/scene/components.hpp"
#include "cave/scene/gltf_import.hpp"
#include "cave/scene/skinning.hpp"
#include "cave/scene/transform.hpp"
#include "test_paths.hpp"

namespace cave {

namespace {
GltfModel load(AssetStore& assets, const std::string& name) { return import_gltf(test::shared_data("gltf/" + name), assets); }

void expect_vec(vec3 a, vec3 b, float eps = 1e-5f) {
    EXPECT_NEAR(a.x, b.x, eps);
    EXPECT_NEAR(a.y, b.y, eps);
    EXPECT_NEAR(a.z, b.z, eps);
}
void expect_quat(vec4 q, vec4 expected, float eps = 1e-4f) {
    // q and -q are the same rotation
    if (glm::dot(q, expected) < 0) q = -q;
    EXPECT_NEAR(q.x, expected.x, eps);
    EXPECT_NEAR(q.y, expected.y, eps);
    EXPECT_NEAR(q.z, expected.z, eps);
    EXPECT_NEAR(q.w, expected.w, eps);
}
}  // namespace

namespace {
// Decodes a base64 data: URI (the samples' embedded buffers) so the tests can write the
// same asset as .gltf + external .bin and as .glb.
std::string decode_base64(const std::string& text) {
    static const std::string alphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    int value = 0, bits = -8;
    for (char c : text) {
        const auto pos = alphabet.find(c);
        if (pos == std::string::npos) continue;  // padding
        value = (value << 6) + static_cast<int>(pos);
        bits += 6;
        if (bits >= 0) {
            out.push_back(static_cast<char>((value >> bits) & 0xFF));
            bits -= 8;
        }
    }
    return out;
}

void expect_box(const GltfModel& m, const AssetStore& assets) {
    ASSERT_EQ(m.meshes.size(), 1u);
    const MeshPrimitive& p = assets.get(m.meshes[0]).primitives[0];
    EXPECT_EQ(p.vertex_count(), 24u);
    EXPECT_EQ(p.indices.size(), 36u);
    EXPECT_FLOAT_EQ(p.bounds.max.x, 0.5f);
}
}  // namespace

// The same Box as .gltf with an external .bin buffer, and as a binary .glb.
TEST(GltfSamples, BoxWithAnExternalBufferAndAsGlb) {
    std::ifstream in(test::shared_data("gltf/Box.gltf"));
    nlohmann::json j = nlohmann::json::parse(in);
    const std::string uri = j["buffers"][0]["uri"];
    const std::string bin = decode_base64(uri.substr(uri.find(',') + 1));
    ASSERT_EQ(bin.size(), j["buffers"][0]["byteLength"].get<std::size_t>());
    const auto dir = test::output_dir("gltf_external_and_glb");

    nlohmann::json external = j;
    external["buffers"][0]["uri"] = "box.bin";
    std::ofstream(dir / "box.bin", std::ios::binary) << bin;
    std::ofstream(dir / "box.gltf") << external.dump();
    AssetStore a;
    expect_box(import_gltf(dir / "box.gltf", a), a);

    // GLB: 12-byte header, a JSON chunk and a BIN chunk, each padded to 4 bytes.
    nlohmann::json binary = j;
    binary["buffers"][0].erase("uri");
    std::string json_text = binary.dump();
    while (json_text.size() % 4) json_text.push_back(' ');
    std::string bin_chunk = bin;
    while (bin_chunk.size() % 4) bin_chunk.push_back('\0');
    auto u32 = [](std::uint32_t v) { return std::string(reinterpret_cast<const char*>(&v), 4); };
    const auto total = static_cast<std::uint32_t>(12 + 8 + json_text.size() + 8 + bin_chunk.size());
    std::ofstream(dir / "box.glb", std::ios::binary)
        << "glTF" << u32(2) << u32(total) << u32(static_cast<std::uint32_t>(json_text.size())) << "JSON" << json_text
        << u32(static_cast<std::uint32_t>(bin_chunk.size())) << std::string("BIN\0", 4) << bin_chunk;
    AssetStore b;
    expect_box(import_gltf(dir / "box.glb", b), b);
}

TEST(GltfSamples, Box) {
    AssetStore assets;
    const GltfModel m = load(assets, "Box.gltf");
    ASSERT_EQ(m.nodes.size(), 2u);
    ASSERT_EQ(m.meshes.size(), 1u);
    const Mesh& mesh = assets.get(m.meshes[0]);
    EXPECT_EQ(mesh.name, "Mesh");
    ASSERT_EQ(mesh.primitives.size(), 1u);
    const MeshPrimitive& p = mesh.primitives[0];
    EXPECT_EQ(p.vertex_count(), 24u);
    EXPECT_EQ(p.indices.size(), 36u);
    EXPECT_EQ(p.triangle_count(), 12u);
    EXPECT_EQ(p.normals.size(), 24u);
    EXPECT_TRUE(p.uvs.empty());
    expect_vec(p.bounds.min, {-0.5f, -0.5f, -0.5f});
    expect_vec(p.bounds.max, {0.5f, 0.5f, 0.5f});
    for (vec3 n : p.normals) EXPECT_NEAR(glm::length(n), 1.0f, 1e-5f);
    EXPECT_EQ(*std::max_element(p.indices.begin(), p.indices.end()), 23u);
    // Material: pbrMetallicRoughness.baseColorFactor [0.8, 0, 0, 1].
    const Material& mat = assets.get(p.material);
    EXPECT_FLOAT_EQ(mat.base_color_factor.r, 0.8f);
    EXPECT_FLOAT_EQ(mat.base_color_factor.a, 1.0f);
    // The root node's matrix turns Z-up into Y-up: -90 degrees about X.
    EXPECT_EQ(m.nodes[0].children, std::vector<int>{1});
    const vec3 y_axis = m.nodes[0].rotation * vec3(0, 1, 0);
    expect_vec(y_axis, {0, 0, -1});
    // Instantiated: the child mesh node's world bounds stay the unit cube.
    World w;
    const GltfInstance inst = instantiate_gltf(w, m);
    update_world_transforms(w);
    ASSERT_EQ(inst.roots.size(), 1u);
    EXPECT_EQ(children_of(w, inst.roots[0]).size(), 1u);
    EXPECT_TRUE(w.has<MeshRenderer>(inst.node_entities[1]));
    expect_vec(m.bounds.min, {-0.5f, -0.5f, -0.5f});
}

TEST(GltfSamples, BoxVertexColors) {
    AssetStore assets;
    const GltfModel m = load(assets, "BoxVertexColors.gltf");
    const MeshPrimitive& p = assets.get(m.meshes[0]).primitives[0];
    EXPECT_EQ(p.vertex_count(), 24u);
    ASSERT_EQ(p.colors.size(), 24u);
    // COLOR_0 is float VEC3: alpha defaults to 1. First four are black, red, yellow, green.
    EXPECT_EQ(p.colors[0], vec4(0, 0, 0, 1));
    EXPECT_EQ(p.colors[1], vec4(1, 0, 0, 1));
    EXPECT_EQ(p.colors[2], vec4(1, 1, 0, 1));
    EXPECT_EQ(p.colors[3], vec4(0, 1, 0, 1));
    for (vec4 c : p.colors) {
        for (int k = 0; k < 4; ++k) {
            EXPECT_GE(c[k], 0.0f);
            EXPECT_LE(c[k], 1.0f);
        }
    }
    EXPECT_FALSE(p.material.valid());  // no material: the renderer's default
    expect_vec(p.bounds.min, {0, 0, 0});
    expect_vec(p.bounds.max, {1, 1, 1});
}

TEST(GltfSamples, TriangleWithoutIndices) {
    AssetStore assets;
    const GltfModel m = load(assets, "TriangleWithoutIndices.gltf");
    const MeshPrimitive& p = assets.get(m.meshes[0]).primitives[0];
    EXPECT_EQ(p.vertex_count(), 3u);
    EXPECT_TRUE(p.indices.empty());
    EXPECT_EQ(p.triangle_count(), 1u);
    EXPECT_TRUE(p.normals.empty());
    expect_vec(p.positions[1], {1, 0, 0});
    expect_vec(p.positions[2], {0, 1, 0});
}

TEST(GltfSamples, SimpleMeshesShareOneMesh) {
    AssetStore assets;
    const GltfModel m = load(assets, "SimpleMeshes.gltf");
    ASSERT_EQ(m.nodes.size(), 2u);
    EXPECT_EQ(m.nodes[0].mesh, 0);
    EXPECT_EQ(m.nodes[1].mesh, 0);
    expect_vec(m.nodes[1].translation, {1, 0, 0});
    EXPECT_EQ(assets.mesh_count(), 1u);
    const MeshPrimitive& p = assets.get(m.meshes[0]).primitives[0];
    EXPECT_EQ(p.vertex_count(), 3u);
    EXPECT_EQ(p.indices, (std::vector<std::uint32_t>{0, 1, 2}));
    World w;
    const GltfInstance inst = instantiate_gltf(w, m);
    update_world_transforms(w);
    EXPECT_EQ(w.get<MeshRenderer>(inst.node_entities[0]).mesh, w.get<MeshRenderer>(inst.node_entities[1]).mesh);
    expect_vec(w.get<Transform>(inst.node_entities[1]).world_position(), {1, 0, 0});
    expect_vec(m.bounds.max, {2, 1, 0});
}

TEST(GltfSamples, Cameras) {
    AssetStore assets;
    const GltfModel m = load(assets, "Cameras.gltf");
    ASSERT_EQ(m.cameras.size(), 2u);
    const Camera& persp = m.cameras[0];
    EXPECT_EQ(persp.projection, Camera::Projection::perspective);
    EXPECT_FLOAT_EQ(persp.yfov, 0.7f);
    EXPECT_FLOAT_EQ(persp.aspect, 1.0f);
    EXPECT_FLOAT_EQ(persp.znear, 0.01f);
    EXPECT_FLOAT_EQ(persp.zfar, 100.0f);
    const Camera& ortho = m.cameras[1];
    EXPECT_EQ(ortho.projection, Camera::Projection::orthographic);
    EXPECT_FLOAT_EQ(ortho.xmag, 1.0f);
    EXPECT_FLOAT_EQ(ortho.ymag, 1.0f);
    EXPECT_FLOAT_EQ(ortho.zfar, 100.0f);
    EXPECT_EQ(m.nodes[1].camera, 0);
    EXPECT_EQ(m.nodes[2].camera, 1);
    expect_vec(m.nodes[1].translation, {0.5f, 0.5f, 3.0f});
    // Node 0's rotation [-0.383, 0, 0, 0.92375], normalised on import.
    expect_quat(vec4(m.nodes[0].rotation.x, m.nodes[0].rotation.y, m.nodes[0].rotation.z, m.nodes[0].rotation.w),
                glm::normalize(vec4(-0.383f, 0, 0, 0.92375f)));
    World w;
    const GltfInstance inst = instantiate_gltf(w, m);
    EXPECT_EQ(inst.roots.size(), 3u);
    EXPECT_TRUE(w.has<Camera>(inst.node_entities[1]));
    EXPECT_EQ(w.get<Camera>(inst.node_entities[2]).projection, Camera::Projection::orthographic);
    // The projection the file describes: yfov 0.7 rad, aspect 1.
    const mat4 proj = persp.projection_matrix(16.0f / 9.0f);  // the file's aspect wins
    EXPECT_NEAR(proj[1][1], 1.0f / std::tan(0.35f), 1e-5f);
    EXPECT_NEAR(proj[0][0], proj[1][1], 1e-5f);
}

TEST(GltfSamples, AnimatedTriangleRotates) {
    AssetStore assets;
    const GltfModel m = load(assets, "AnimatedTriangle.gltf");
    ASSERT_EQ(m.animations.size(), 1u);
    const AnimationClip& clip = assets.get(m.animations[0]);
    EXPECT_FLOAT_EQ(clip.duration, 1.0f);
    ASSERT_EQ(clip.channels.size(), 1u);
    EXPECT_EQ(clip.channels[0].path, AnimationPath::rotation);
    EXPECT_EQ(clip.channels[0].target_node, 0);
    const AnimationSampler& s = clip.samplers[0];
    EXPECT_EQ(s.interpolation, Interpolation::linear);
    EXPECT_EQ(s.times, (std::vector<float>{0.0f, 0.25f, 0.5f, 0.75f, 1.0f}));
    // Keys: 0, 90, 180, 270, 360 degrees about z; linear means slerp between them.
    const float h = std::sin(glm::radians(22.5f)), c = std::cos(glm::radians(22.5f));
    expect_quat(sample(s, AnimationPath::rotation, 0.125f), {0, 0, h, c});
    expect_quat(sample(s, AnimationPath::rotation, 0.25f), glm::normalize(vec4(0, 0, 0.707f, 0.707f)));
    expect_quat(sample(s, AnimationPath::rotation, 0.5f), {0, 0, 1, 0});
    expect_quat(sample(s, AnimationPath::rotation, -1.0f), {0, 0, 0, 1});  // clamped before the first key
    expect_quat(sample(s, AnimationPath::rotation, 7.0f), {0, 0, 0, 1});  // and after the last

    // Played through an Animator on the entities.
    World w;
    const GltfInstance inst = instantiate_gltf(w, m);
    add_animator(w, inst.roots[0], m, inst, 0);
    update_animators(w, assets, 0.125f);
    const quat r = w.get<Transform>(inst.node_entities[0]).rotation();
    expect_quat(vec4(r.x, r.y, r.z, r.w), {0, 0, h, c});
    update_animators(w, assets, 1.0f);  // loops: 1.125 -> 0.125
    EXPECT_NEAR(w.get<Animator>(inst.roots[0]).time, 0.125f, 1e-6f);
}

TEST(GltfSamples, SimpleSkinPosedAtOneSecond) {
    AssetStore assets;
    const GltfModel m = load(assets, "SimpleSkin.gltf");
    ASSERT_EQ(m.skins.size(), 1u);
    const Skin& skin = assets.get(m.skins[0]);
    EXPECT_EQ(skin.joint_nodes, (std::vector<int>{1, 2}));
    ASSERT_EQ(skin.inverse_bind_matrices.size(), 2u);
    expect_vec(vec3(skin.inverse_bind_matrices[0][3]), {0, -1, 0});  // both bind at y = 1
    expect_vec(vec3(skin.inverse_bind_matrices[1][3]), {0, -1, 0});
    const MeshPrimitive& p = assets.get(m.meshes[0]).primitives[0];
    EXPECT_EQ(p.vertex_count(), 10u);
    EXPECT_EQ(p.indices.size(), 24u);
    ASSERT_EQ(p.joints.size(), 10u);
    ASSERT_EQ(p.weights.size(), 10u);
    for (auto j : p.joints) EXPECT_EQ(j, glm::u16vec4(0, 1, 0, 0));
    EXPECT_EQ(p.weights[2], vec4(0.75f, 0.25f, 0, 0));
    for (vec4 wt : p.weights) EXPECT_NEAR(wt.x + wt.y + wt.z + wt.w, 1.0f, 1e-6f);
    const AnimationClip& clip = assets.get(m.animations[0]);
    EXPECT_EQ(clip.samplers[0].times.size(), 12u);
    EXPECT_FLOAT_EQ(clip.duration, 5.5f);

    World w;
    const GltfInstance inst = instantiate_gltf(w, m);
    ASSERT_TRUE(w.has<SkinnedMesh>(inst.node_entities[0]));
    EXPECT_EQ(w.get<SkinnedMesh>(inst.node_entities[0]).joints, (std::vector<Entity>{inst.node_entities[1], inst.node_entities[2]}));
    std::vector<mat4> palette;

    // Bind pose: every joint matrix is the identity.
    update_world_transforms(w);
    compute_joint_matrices(w, assets, inst.node_entities[0], palette);
    ASSERT_EQ(palette.size(), 2u);
    for (const mat4& jm : palette)
        for (int i = 0; i < 4; ++i)
            for (int k = 0; k < 4; ++k) EXPECT_NEAR(jm[i][k], i == k ? 1.0f : 0.0f, 1e-6f);

    // t = 1 s is key 2: joint 2 turned 90 degrees about z, pivoting at y = 1.
    add_animator(w, inst.roots[0], m, inst, 0);
    update_animators(w, assets, 1.0f);
    update_world_transforms(w);
    const quat r = w.get<Transform>(inst.node_entities[2]).rotation();
    expect_quat(vec4(r.x, r.y, r.z, r.w), glm::normalize(vec4(0, 0, 0.707f, 0.707f)));
    compute_joint_matrices(w, assets, inst.node_entities[0], palette);
    auto skin_vertex = [&](std::size_t v) {
        const vec4 pos(p.positions[v], 1.0f);
        vec4 out(0.0f);
        for (int k = 0; k < 4; ++k) out += p.weights[v][k] * (palette[p.joints[v][k]] * pos);
        return vec3(out);
    };
    expect_vec(skin_vertex(0), {-0.5f, 0.0f, 0.0f}, 1e-4f);  // weight 1 on joint 0: unmoved
    expect_vec(skin_vertex(9), {-1.0f, 1.5f, 0.0f}, 1e-3f);  // (0.5, 2) turned about (0, 1)
    expect_vec(skin_vertex(8), {-1.0f, 0.5f, 0.0f}, 1e-3f);  // (-0.5, 2) turned about (0, 1)
    // Half-weighted vertex 4 at (-0.5, 1): the blend of unmoved and turned positions.
    expect_vec(skin_vertex(4), (vec3(-0.5f, 1.0f, 0.0f) + vec3(0.0f, 0.5f, 0.0f)) * 0.5f, 1e-3f);
}

}  // namespace cave
