#pragma once
// Every device the build knows, in one table (device_catalog.cpp): its id, kind, live
// driver, simulated stand-in, config file and help line. The command line's lists
// (`cave record --devices`, `cave run --devices`), their usage lines and error texts, and
// `cave devices` are all made from it, so a new driver is one row.
//
// Live drivers: keyboard, mouse and gamepads through GLFW, the Wii remote (hidapi), the
// GPIO extinguisher (libgpiod), depth cameras (V4L2 or OpenNI2), ART DTrack (UDP).
// Simulated: the real drivers over simulated hardware where a driver exists (the Wii
// remote's report bytes, the GPIO lines' edges), the engine-rendered Kinect, the HAL's
// head tracker, a tracked checkerboard for the depth calibration.
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "cave/depth/head_tracking_device.hpp"
#include "cave/gpio/gpio_config.hpp"
#include "cave/hal/device.hpp"
#include "cave/input/action_map.hpp"
#include "cave/session/session_config.hpp"
#include "cave/wiimote/wiimote_device.hpp"

struct GLFWwindow;

namespace cave {

// What a device factory may need besides its id.
struct DeviceContext {
    std::filesystem::path content;  // content/: the devices' configs (content/devices/*.json)
    std::uint64_t seed = 1;  // simulated devices draw their own random streams from it
    GLFWwindow* window = nullptr;  // keyboard and mouse read a window's events
};

struct DeviceEntry {
    const char* id;  // "wiimote.0"; "gamepad.N" stands for gamepad.0, gamepad.1, ...
    const char* kind;  // keyboard, mouse, gamepad, wiimote, gpio, depth_camera, tracker, head_tracker, board_tracker
    const char* driver;  // what the live driver reads through (GLFW, hidapi, ...); nullptr: simulated only
    const char* config;  // its config file in the content folder, nullptr: none
    const char* help;  // what the live device is, in a few words (usage texts); nullptr: none
    const char* simulated_help;  // what its simulated stand-in is; nullptr: none
    std::unique_ptr<Device> (*make_live)(const std::string& id, const DeviceContext& context);  // nullptr: none
    std::unique_ptr<Device> (*make_simulated)(const std::string& id, const DeviceContext& context);  // nullptr: none
    bool simulated_by_default = false;  // in `cave record --simulate`'s set when --devices is not given
    bool glfw = false;  // keyboard, mouse, gamepads: a window's (set up by make_window_devices)
    bool tracks_head = false;  // a depth camera whose head tracker can move the rig

    bool live() const { return make_live != nullptr; }
    bool simulated() const { return make_simulated != nullptr; }
};

const std::vector<DeviceEntry>& device_catalog();
// The entry for an id ("gamepad.2" finds gamepad.N); nullptr for an unknown one.
const DeviceEntry* find_device(std::string_view id);

// Which entries a list or a text is about.
enum class DeviceFilter {
    live,  // every live driver
    live_hardware,  // live drivers besides a window's keyboard, mouse and gamepad (cave run --devices)
    simulated,  // every simulated device
};
// "wiimote.0, gpio.extinguisher, ...": the ids, in catalog order.
std::string device_ids(DeviceFilter filter);
// One line per device for a usage text: "  ID  HELP", the help wrapped at `width` columns.
std::string device_usage(DeviceFilter filter, std::size_t indent, std::size_t width = 92);

// Live drivers by id, in order; a depth camera in `track_heads` gets the head tracker on it.
// Throws std::invalid_argument naming the live ids for one without a live driver, and
// ConfigError / std::runtime_error for a bad or missing device config.
std::vector<std::unique_ptr<Device>> make_live_devices(const std::vector<std::string>& ids, const std::filesystem::path& content,
                                                       const HeadTrackedCameras& track_heads = {});
// A window's keyboard and mouse, and gamepad 0: the desktop's input, set up in this one place.
std::vector<std::unique_ptr<Device>> make_window_devices(GLFWwindow* window);
// The simulated devices of one session (`cave record --simulate`). With board.0 among them
// it is a depth-calibration session: board.0 is a 6-DOF tracker reporting a checkerboard
// swept through kinect.0's view, and the synthetic cameras render that board instead of
// the trainee. Throws std::invalid_argument naming the simulated ids for an unknown one.
std::vector<std::unique_ptr<Device>> make_simulated_devices(const std::vector<std::string>& ids, std::uint64_t seed,
                                                            const std::filesystem::path& content);
std::vector<std::string> default_simulated_devices();  // wiimote.0, kinect.0, head.0, gpio.extinguisher

// Whether a live device is there now, as its driver finds it (connect, and for a network
// tracker a first datagram): the reason when not ("no Wii remote found (HID vendor
// 0x057e, ...)", "cannot open /dev/gpiochip0: ...", "no display: ...").
struct DevicePresence {
    bool present = false;
    std::string reason;  // empty when present
};
DevicePresence probe_device(const std::string& id, const DeviceContext& context);

// The seed a simulated device draws its randomness from, for a session seed.
std::uint64_t device_seed(std::uint64_t seed, const std::string& id);
// The devices' configs: content/devices/wiimote.json and gpio-extinguisher.json (the
// defaults when there is none).
wiimote::WiimoteConfig wiimote_config(const std::filesystem::path& content);
GpioConfig gpio_config(const std::filesystem::path& content);
// A depth camera whose head tracker can move the rig: kinect.0 (the paper's) and kinect.1.
bool is_depth_camera(const std::string& id);
// A camera's mount, capture and tracker: kinect.0's content/devices/kinect.json (the
// defaults when there is none), kinect.N's kinect-N.json (required: std::runtime_error).
KinectHeadConfig kinect_config(const std::filesystem::path& content, const std::string& id = "kinect.0");

// The head sources a device gives the action map.
// Binds the tracked head to the Kinect tracker's stream (kinect.0.head), and with a second
// camera fuses kinect.1.head with it. Its poses are bound with min_confidence 0: the tracker
// holds and fades by itself, so every pose it sends is the one to use.
void follow_kinect_head(ActionMapConfig& actions, bool second_camera = false);
// The network trackers that can be the head source (`--head-source dtrack|natnet|vrpn`): each
// one's pose stream is the trainee's tracked glasses.
struct HeadPoseTracker {
    const char* source;  // the --head-source name
    const char* device;  // its device id ("dtrack.0")
    const char* what;  // for help texts
};
const std::vector<HeadPoseTracker>& head_trackers();
const HeadPoseTracker* find_head_tracker(std::string_view source);  // null when not a tracker's
// The head from the tracker's pose stream.
void follow_tracker_head(ActionMapConfig& actions, const HeadPoseTracker& tracker);

}  // namespace cave
