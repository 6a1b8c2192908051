// libFuzzer: arbitrary bytes as a glTF model (tools/fuzz): the first byte picks a .glb
// (binary) or a .gltf (JSON), the rest is the file. tinygltf parses it, then our importer
// reads its accessors into meshes; the only answer to bad input is a ConfigError naming the
// file. Whatever tinygltf cannot take safely must be caught before or around it
// (docs/engine.md).
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include "cave/core/config.hpp"
#include "cave/ecs/world.hpp"
#include "cave/scene/gltf_import.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    if (size < 1) return 0;
    static const std::filesystem::path dir = [] {
        const auto d = std::filesystem::temp_directory_path() / ("cave-fuzz-gltf-" + std::to_string(::getpid()));
        std::filesystem::create_directories(d);
        return d;
    }();
    const std::filesystem::path file = dir / (data[0] % 2 == 0 ? "model.glb" : "model.gltf");
    {
        std::ofstream out(file, std::ios::binary | std::ios::trunc);
        out.write(reinterpret_cast<const char*>(data + 1), static_cast<std::streamsize>(size - 1));
    }
    try {
        cave::AssetStore assets;
        const cave::GltfModel model = cave::import_gltf(file, assets);
        cave::World world;
        (void)cave::instantiate_gltf(world, model);
    } catch (const cave::ConfigError&) {}
    return 0;
}
