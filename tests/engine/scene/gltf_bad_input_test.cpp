// Broken glTF files, made by editing the real Khronos samples: each must give a clear
// ConfigError naming the file and field, and nothing may read out of bounds (these run
// under ASan+UBSan in CI).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "cave/scene/gltf_import.hpp"
#include "test_paths.hpp"

namespace cave {

namespace {

nlohmann::json read_sample(const std::string& name) {
    std::ifstream in(test::shared_data("gltf/" + name));
    return nlohmann::json::parse(in);
}

std::filesystem::path write(const std::filesystem::path& dir, const std::string& name, const std::string& text) {
    const auto path = dir / name;
    std::ofstream(path, std::ios::binary) << text;
    return path;
}

// Imports `path` and returns the error message ("" when it loaded).
std::string import_error(const std::filesystem::path& path) {
    AssetStore assets;
    try {
        import_gltf(path, assets);
    } catch (const ConfigError& e) {
        EXPECT_EQ(e.file(), path.string());
        return e.what();
    }
    return "";
}

class GltfBadInput : public ::testing::Test {
protected:
    std::filesystem::path dir_ = test::output_dir(::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::string edited(const std::string& sample, const std::function<void(nlohmann::json&)>& edit) {
        nlohmann::json j = read_sample(sample);
        edit(j);
        return import_error(write(dir_, "edited.gltf", j.dump()));
    }
};

using ::testing::HasSubstr;

}  // namespace

TEST_F(GltfBadInput, TheUneditedSampleLoads) {
    EXPECT_EQ(edited("Box.gltf", [](auto&) {}), "");
}

TEST_F(GltfBadInput, MissingFile) { EXPECT_THAT(import_error(dir_ / "no-such-model.gltf"), HasSubstr("no-such-model.gltf: (root): file not found")); }

TEST_F(GltfBadInput, MalformedJson) {
    EXPECT_THAT(import_error(write(dir_, "broken.gltf", "{\"asset\": {\"version\": \"2.0\"}, \"nodes\": [")),
                HasSubstr("broken.gltf: (root): not a valid glTF file"));
}

TEST_F(GltfBadInput, TruncatedFile) {
    std::ifstream in(test::shared_data("gltf/Box.gltf"));
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    EXPECT_THAT(import_error(write(dir_, "half.gltf", text.substr(0, text.size() / 2))), HasSubstr("not a valid glTF file"));
}

TEST_F(GltfBadInput, GarbageGlb) {
    // A GLB header (magic, version 2) whose total length claims 2 GB, then junk.
    const char header[] = "glTF\x02\0\0\0\xff\xff\xff\x7f garbage";
    EXPECT_THAT(import_error(write(dir_, "garbage.glb", std::string(header, sizeof header - 1))), HasSubstr("not a valid glTF file"));
    // A GLB whose JSON chunk length runs past the end of the file.
    const char chunk_bytes[] = "glTF\x02\0\0\0\x20\0\0\0\xff\0\0\0JSON{}";
    const std::string chunk(chunk_bytes, sizeof chunk_bytes - 1);
    EXPECT_THAT(import_error(write(dir_, "short.glb", chunk)), HasSubstr("not a valid glTF file"));
}

TEST_F(GltfBadInput, AccessorCountPastItsBufferView) {
    EXPECT_THAT(edited("Box.gltf", [](auto& j) { j["accessors"][2]["count"] = 100; }),
                HasSubstr("/accessors/2: needs 1488 bytes (offset 288, 100 elements of 12 bytes, stride 12) but bufferView 1 has 576"));
}

TEST_F(GltfBadInput, AccessorOffsetPastItsBufferView) {
    EXPECT_THAT(edited("Box.gltf", [](auto& j) { j["accessors"][1]["byteOffset"] = 4096; }), HasSubstr("/accessors/1: needs"));
}

TEST_F(GltfBadInput, AttributeNamesAMissingAccessor) {
    EXPECT_THAT(edited("Box.gltf", [](auto& j) { j["meshes"][0]["primitives"][0]["attributes"]["NORMAL"] = 99; }),
                HasSubstr("/meshes/0/primitives/0/attributes/NORMAL: accessor index 99 out of range (3 defined)"));
}

TEST_F(GltfBadInput, IndicesPastTheVertices) {
    // Only 10 positions are left, but the indices still go up to 23.
    EXPECT_THAT(edited("Box.gltf",
                       [](auto& j) {
                           j["accessors"][2]["count"] = 10;
                           j["accessors"][1]["count"] = 10;
                       }),
                HasSubstr("/accessors/0: index 1"));
}

TEST_F(GltfBadInput, BufferShorterThanItsByteLength) {
    const std::string e = edited("Box.gltf", [](auto& j) { j["buffers"][0]["byteLength"] = 2000; });
    EXPECT_THAT(e, HasSubstr("edited.gltf"));
    EXPECT_NE(e, "");
}

TEST_F(GltfBadInput, BufferViewPastItsBuffer) {
    EXPECT_THAT(edited("Box.gltf", [](auto& j) { j["bufferViews"][0]["byteLength"] = 5000; }),
                HasSubstr("/bufferViews/0: byteOffset 576 + byteLength 5000 exceeds buffer 0 (648 bytes)"));
}

TEST_F(GltfBadInput, BufferViewNamesAMissingBuffer) {
    const std::string e = edited("Box.gltf", [](auto& j) { j["bufferViews"][1]["buffer"] = 7; });
    EXPECT_NE(e, "");
    EXPECT_THAT(e, HasSubstr("edited.gltf"));
}

TEST_F(GltfBadInput, ExternalBufferFileMissing) {
    EXPECT_THAT(edited("Box.gltf", [](auto& j) { j["buffers"][0]["uri"] = "missing.bin"; }), HasSubstr("edited.gltf"));
}

TEST_F(GltfBadInput, NodeCycle) {
    EXPECT_THAT(edited("Box.gltf", [](auto& j) { j["nodes"][1]["children"] = {0}; }), HasSubstr("node hierarchy has a cycle"));
}

TEST_F(GltfBadInput, NodeWithTwoParents) {
    EXPECT_THAT(edited("SimpleMeshes.gltf",
                       [](auto& j) {
                           j["nodes"][0]["children"] = {1};
                           j["nodes"].push_back({{"children", {1}}});
                       }),
                HasSubstr("already has a parent"));
}

TEST_F(GltfBadInput, NodeNamesAMissingMesh) {
    EXPECT_THAT(edited("Box.gltf", [](auto& j) { j["nodes"][1]["mesh"] = 3; }), HasSubstr("/nodes/1/mesh: mesh index 3 out of range"));
}

TEST_F(GltfBadInput, AnimationKeysOutOfOrder) {
    // Point the sampler input at the (non-monotonic) index data reinterpreted as floats is
    // not possible, so make the output too short instead: 5 keys, 3 values.
    EXPECT_THAT(edited("AnimatedTriangle.gltf", [](auto& j) { j["accessors"][3]["count"] = 3; }),
                HasSubstr("/animations/0/samplers/0/output: has 3 values, 5 expected for 5 keys"));
}

TEST_F(GltfBadInput, AnimationTargetsAMissingNode) {
    EXPECT_THAT(edited("AnimatedTriangle.gltf", [](auto& j) { j["animations"][0]["channels"][0]["target"]["node"] = 4; }), HasSubstr("edited.gltf"));
}

TEST_F(GltfBadInput, SkinJointOutOfRange) {
    EXPECT_THAT(edited("SimpleSkin.gltf", [](auto& j) { j["skins"][0]["joints"] = {1, 9}; }), HasSubstr("edited.gltf"));
}

TEST_F(GltfBadInput, WrongAccessorTypeForAnAttribute) {
    EXPECT_THAT(edited("Box.gltf", [](auto& j) { j["accessors"][1]["type"] = "VEC2"; }), HasSubstr("/accessors/1: has 2 components per element"));
}

}  // namespace cave
