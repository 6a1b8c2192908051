#pragma once
// The devices a session can record or play with, by id, configured from content/devices/:
// the simulated set (`cave record --simulate`: the real drivers over simulated hardware
// where a driver exists -- the Wii remote's bytes, the GPIO lines' edges) and the live
// drivers (hidapi, libgpiod, GLFW).
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "cave/depth/head_tracking_device.hpp"
#include "cave/gpio/gpio_config.hpp"
#include "cave/wiimote/wiimote_device.hpp"
#include "cave/hal/device.hpp"
#include "cave/input/action_map.hpp"

namespace cave {

// The seed a simulated device draws its randomness from, for a session seed.
std::uint64_t device_seed(std::uint64_t seed, const std::string& id);
std::vector<std::string> simulated_session_devices();  // wiimote.0, kinect.0, head.0, gpio.extinguisher
// Throws std::invalid_argument naming the valid ids; ConfigError for a bad device config.
std::unique_ptr<Device> make_simulated_session_device(const std::string& id, std::uint64_t seed, const std::filesystem::path& content);
// The simulated devices of one session. With board.0 among them it is a depth-calibration
// session: board.0 is a 6-DOF tracker reporting a checkerboard swept through kinect.0's
// view, and the synthetic cameras render that board instead of the trainee.
std::vector<std::unique_ptr<Device>> make_simulated_session_devices(const std::vector<std::string>& ids, std::uint64_t seed,
                                                                    const std::filesystem::path& content);
// wiimote.0 (hidapi), gpio.extinguisher (libgpiod), kinect.0 / kinect.1 (V4L2 or OpenNI2),
// dtrack.0 (an ART tracker's UDP output, content/devices/dtrack.json); nullptr for other ids.
std::unique_ptr<Device> make_live_driver(const std::string& id, const std::filesystem::path& content);
// content/devices/wiimote.json and gpio-extinguisher.json (the defaults when there is none).
wiimote::WiimoteConfig wiimote_config(const std::filesystem::path& content);
GpioConfig gpio_config(const std::filesystem::path& content);
// The depth cameras that track the head: kinect.0 (the paper's) and kinect.1 (a second one).
bool is_kinect(const std::string& id);
// A camera's mount, capture and tracker: kinect.0's content/devices/kinect.json (the
// defaults when there is none), kinect.N's kinect-N.json (required: std::runtime_error).
KinectHeadConfig kinect_config(const std::filesystem::path& content, const std::string& id = "kinect.0");
// Binds the tracked head to the Kinect tracker's stream (kinect.0.head), and with a second
// camera fuses kinect.1.head with it. Its poses are bound with min_confidence 0: the tracker
// holds and fades by itself, so every pose it sends is the one to use.
// The head from an ART DTrack tracker's body (dtrack.0's pose: the trainee's tracked glasses).
void follow_dtrack_head(ActionMapConfig& actions);
void follow_kinect_head(ActionMapConfig& actions, bool second_camera = false);

}  // namespace cave
