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
// wiimote.0 (hidapi) and gpio.extinguisher (libgpiod); nullptr for other ids.
std::unique_ptr<Device> make_live_driver(const std::string& id, const std::filesystem::path& content);
// content/devices/wiimote.json and gpio-extinguisher.json (the defaults when there is none).
wiimote::WiimoteConfig wiimote_config(const std::filesystem::path& content);
GpioConfig gpio_config(const std::filesystem::path& content);
// content/devices/kinect.json (the defaults when there is none): the camera's mount, capture and tracker.
KinectHeadConfig kinect_config(const std::filesystem::path& content);
// Binds the tracked head to the Kinect tracker's stream (kinect.0.head). Its poses are bound
// with min_confidence 0: the tracker holds and fades by itself, so every pose it sends is the
// one to use.
void follow_kinect_head(ActionMapConfig& actions);

}  // namespace cave
