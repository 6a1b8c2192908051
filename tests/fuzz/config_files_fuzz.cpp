// libFuzzer: arbitrary bytes as the JSON files an installer or a designer writes
// (tools/fuzz): the first byte picks which -- a display rig, an input map, a lens file, a
// scene, a device's file (a Kinect's head tracking, DTrack, NatNet, VRPN, GPIO, a camera
// pose, a USB topology, the Wii remote) or the xAPI settings -- the rest is the file. JSON through ConfigNode into its loader; the only answer
// to bad input is a ConfigError naming the file and field. (Scenario files have their own
// target.)

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>

#include "cave/core/config.hpp"
#include "cave/depth/camera_pose.hpp"
#include "cave/depth/head_tracking_device.hpp"
#include "cave/display/display_config.hpp"
#include "cave/gpio/gpio_config.hpp"
#include "cave/ecs/world.hpp"
#include "cave/hal/lens_model.hpp"
#include "cave/input/action_map.hpp"
#include "cave/kinect/usb_topology.hpp"
#include "cave/records/xapi.hpp"
#include "cave/scene/behaviour.hpp"
#include "cave/scene/scene_loader.hpp"
#include "cave/tracker/dtrack.hpp"
#include "cave/tracker/natnet.hpp"
#include "cave/tracker/vrpn.hpp"
#include "cave/warp/correction_files.hpp"
#include "cave/wiimote/wiimote_device.hpp"
#include "fuzz_file.hpp"
#include "json_mutator.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    if (size < 1) return 0;
    // In a folder of its own: a scene's relative paths (models, prefabs) resolve inside it.
    const auto file = cave::fuzz::write_input("file.json", data + 1, size - 1);
    try {
        switch (data[0] % 14) {
            case 0: (void)cave::load_display_config(file); break;
            case 1: (void)cave::load_action_map(file); break;
            case 2: (void)cave::load_lens_model(file); break;
            case 3: {
                cave::World world;
                cave::AssetStore assets;
                const cave::BehaviourRegistry behaviours;
                (void)cave::SceneLoader(world, assets, behaviours).load_file(file);
                break;
            }
            // The device files an installer writes (content/devices/, docs/installing.md).
            case 4: (void)cave::load_kinect_head_config(file); break;
            case 5: (void)cave::load_dtrack_config(file); break;
            case 6: (void)cave::load_gpio_config(file); break;
            case 7: (void)cave::load_camera_pose(file); break;
            case 8: (void)cave::load_usb_topology(file); break;
            case 9: (void)cave::wiimote::load_wiimote_config(file.string()); break;
            case 10: (void)cave::natnet::load_config(file); break;
            case 11: (void)cave::vrpn::load_config(file); break;
            case 12: (void)cave::load_correction_json(file); break;  // a projector's warp and blend
            default: (void)cave::load_xapi_settings(file);  // content/records/xapi.json
        }
    } catch (const cave::ConfigError&) {}
    return 0;
}

#ifdef CAVE_LIBFUZZER
// Structure-aware: the file (after the byte that picks its kind) stays JSON, one node
// changed (json_mutator.hpp); now and then the kind changes instead, so a scene is read as
// a display rig.
extern "C" std::size_t LLVMFuzzerMutate(std::uint8_t* data, std::size_t size, std::size_t max_size);
extern "C" std::size_t LLVMFuzzerCustomMutator(std::uint8_t* data, std::size_t size, std::size_t max_size, unsigned seed) {
    if (size < 2 || max_size < 2) return LLVMFuzzerMutate(data, size, max_size);
    if (seed % 16 == 0) {
        data[0] = static_cast<std::uint8_t>(data[0] + 1 + seed / 16 % 10);
        return size;
    }
    return 1 + cave::fuzz::mutate_json(data + 1, size - 1, max_size - 1, seed, LLVMFuzzerMutate);
}
#endif
