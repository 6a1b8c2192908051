#pragma once
// Simulated devices: deterministic stand-ins for the hardware, driven by the simulation
// clock (polled, never threaded), for `cave record --simulate`, benchmarks and tests.
// They produce what the real devices produce -- the Wii remote raw HID reports (report
// 0x31: core buttons + accelerometer) as well as the decoded streams, the depth camera
// 640x480 frames in millimetres -- from a seed and the time alone.
#include <memory>
#include <string>
#include <vector>

#include "cave/hal/device.hpp"

namespace cave {

// Names: "wiimote.0" (100 Hz: hid, buttons, accel), "kinect.0" (30 Hz depth frames of a
// person walking 2.8 m away), "head.0" (30 Hz head pose), "gpio.extinguisher" (lever and
// safety-pin edges). An empty list means all of them.
std::vector<std::string> simulated_device_names();
// Throws std::invalid_argument naming the valid names for an unknown one.
std::unique_ptr<Device> make_simulated_device(const std::string& name, std::uint64_t seed);

}  // namespace cave
