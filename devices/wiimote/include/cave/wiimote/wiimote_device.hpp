#pragma once
// The Wii remote as a HAL device: a Transport, the Driver over it, the aim solver and
// its 1-euro smoothing. Streams (in this order; bindings name them "wiimote.0.<stream>"):
//   hid      raw_bytes  every input report as it came (the recording keeps the truth)
//   buttons  buttons    core buttons: bit i is element i ("2", "1", "B", "A", "Minus", "", "", "Home",
//                       "Left", "Right", "Down", "Up", "Plus"), alias "button"
//   accel    vec3 g     calibrated accelerometer, body frame (aim.hpp)
//   ir       ir_dots    the dots the camera sees, pixels
//   aim      pose       the aim ray, smoothed: origin, orientation (local -z along the ray), confidence
//                       1 with two or more dots, 0.6 with one, 0 when lost (the last good ray held)
//   aim_raw  pose       the same, unsmoothed
//   stick    axes       Nunchuk stick x, y in [-1, 1] (only while a Nunchuk is calibrated)
//   nunchuk  buttons    Nunchuk buttons, bit 0 "C", bit 1 "Z"
//   status   axes       battery (0..1), battery_low, extension, nunchuk (0/1), on every status report
#include <functional>
#include <memory>
#include <string>

#include "cave/core/one_euro.hpp"
#include "cave/hal/device.hpp"
#include "cave/wiimote/aim.hpp"
#include "cave/wiimote/driver.hpp"
#include "cave/wiimote/simulated_remote.hpp"
#include "cave/wiimote/transport.hpp"

namespace cave::wiimote {

struct WiimoteConfig {
    std::string id = "wiimote.0";
    std::string hid_path;  // empty: the first Wii remote found
    DriverConfig driver;
    AimConfig aim;
    // Smoothing of the aim direction. At 100 Hz with these values the ray lags a steady
    // sweep by the amount docs/wiimote.md reports, and holds still within the camera's jitter.
    OneEuroParams aim_filter{100.0, 1.0, 1.5, 1.0};
};
// The defaults: four emitters, one at each upper corner of the Kassel CAVE's centre wall
// and one at mid-height on each side wall's front edge, the extinguisher held at hip height.
WiimoteConfig default_wiimote_config();
// content/devices/wiimote.json style: {"emitters": [[x, y, z], ...], "remote_position": [x, y, z],
// "camera": {"hfov_deg", "cx", "cy"}, "ir_sensitivity": 1..5, "reporting_mode": "0x37",
// "hid_path": "...", "filter": {"min_cutoff", "beta", "d_cutoff"}}. Throws ConfigError.
WiimoteConfig load_wiimote_config(const std::string& path);

using TransportOpener = std::function<std::unique_ptr<Transport>(std::string& error)>;
// `polled`: the transport runs on the simulation clock (simulated or replayed bytes).
std::unique_ptr<Device> make_wiimote_device(WiimoteConfig config, TransportOpener open, bool polled);

// The real remote over hidapi (hidraw): vendor 0x057E, products 0x0306 and 0x0330.
std::unique_ptr<Transport> open_hidapi_transport(const std::string& path, std::string& error);
std::unique_ptr<Device> make_hidapi_wiimote(WiimoteConfig config);

// The simulated remote behind the same driver. `remote` is shared so a test can switch it
// off and on, pull the Nunchuk, drain the battery.
std::unique_ptr<Device> make_simulated_wiimote(WiimoteConfig config, std::shared_ptr<SimulatedRemote> remote);
// The demo session's extinguisher: sweeps across the centre wall, squeezes the lever (B)
// for a few seconds at a time, walks with the Nunchuk now and then; emitter 1 is hidden
// by the trainee's arm for a while every few seconds.
RemoteScript demo_extinguisher_script(const WiimoteConfig& config);
std::shared_ptr<SimulatedRemote> make_demo_remote(const WiimoteConfig& config, std::uint64_t seed);

}  // namespace cave::wiimote
