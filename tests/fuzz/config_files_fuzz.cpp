// libFuzzer: arbitrary bytes as the JSON files an installer or a designer writes
// (tools/fuzz): the first byte picks which -- a display rig, an input map, a lens file, a
// scene -- the rest is the file. JSON through ConfigNode into its loader; the only answer
// to bad input is a ConfigError naming the file and field. (Scenario files have their own
// target.)

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>

#include "cave/core/config.hpp"
#include "cave/display/display_config.hpp"
#include "cave/ecs/world.hpp"
#include "cave/hal/lens_model.hpp"
#include "cave/input/action_map.hpp"
#include "cave/scene/behaviour.hpp"
#include "cave/scene/scene_loader.hpp"
#include "fuzz_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    if (size < 1) return 0;
    // In a folder of its own: a scene's relative paths (models, prefabs) resolve inside it.
    const auto file = cave::fuzz::write_input("file.json", data + 1, size - 1);
    try {
        switch (data[0] % 4) {
            case 0: (void)cave::load_display_config(file); break;
            case 1: (void)cave::load_action_map(file); break;
            case 2: (void)cave::load_lens_model(file); break;
            default: {
                cave::World world;
                cave::AssetStore assets;
                const cave::BehaviourRegistry behaviours;
                (void)cave::SceneLoader(world, assets, behaviours).load_file(file);
            }
        }
    } catch (const cave::ConfigError&) {}
    return 0;
}
