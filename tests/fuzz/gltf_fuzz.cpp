// libFuzzer: arbitrary bytes as a glTF model (tools/fuzz): the first byte picks a .glb
// (binary) or a .gltf (JSON), the rest is the file. tinygltf parses it, then our importer
// reads its accessors into meshes; the only answer to bad input is a ConfigError naming the
// file. Whatever tinygltf cannot take safely must be caught before or around it
// (docs/engine.md).

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>

#include "cave/core/config.hpp"
#include "cave/ecs/world.hpp"
#include "cave/scene/gltf_import.hpp"
#include "fuzz_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    if (size < 1) return 0;
    const auto file = cave::fuzz::write_input(data[0] % 2 == 0 ? "model.glb" : "model.gltf", data + 1, size - 1);
    try {
        cave::AssetStore assets;
        const cave::GltfModel model = cave::import_gltf(file, assets);
        cave::World world;
        (void)cave::instantiate_gltf(world, model);
    } catch (const cave::ConfigError&) {}
    return 0;
}
