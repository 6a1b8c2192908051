#include "session_devices.hpp"

#include <stdexcept>

#include "cave/core/hash.hpp"
#include "cave/gpio/gpio_config.hpp"
#include "cave/gpio/gpio_extinguisher.hpp"
#include "cave/hal/simulated_devices.hpp"
#include "synthetic_kinect_device.hpp"
#include "cave/depth/head_tracking_device.hpp"
#include "cave/wiimote/wiimote_device.hpp"

namespace cave {

wiimote::WiimoteConfig wiimote_config(const std::filesystem::path& content) {
    const auto file = content / "devices" / "wiimote.json";
    return std::filesystem::exists(file) ? wiimote::load_wiimote_config(file.string()) : wiimote::default_wiimote_config();
}
GpioConfig gpio_config(const std::filesystem::path& content) {
    const auto file = content / "devices" / "gpio-extinguisher.json";
    return std::filesystem::exists(file) ? load_gpio_config(file) : GpioConfig{};
}

void follow_kinect_head(ActionMapConfig& actions) {
    actions.head.channel = "kinect.0.head";
    actions.head.min_confidence = 0.0f;
}

KinectHeadConfig kinect_config(const std::filesystem::path& content) {
    const auto file = content / "devices" / "kinect.json";
    return std::filesystem::exists(file) ? load_kinect_head_config(file) : KinectHeadConfig{};
}

// Each simulated device draws its own random stream from the session seed.
std::uint64_t device_seed(std::uint64_t seed, const std::string& id) {
    std::uint64_t state = seed ^ fnv1a64(id);
    return splitmix64(state);
}

std::vector<std::string> simulated_session_devices() { return {"wiimote.0", "kinect.0", "head.0", "gpio.extinguisher"}; }

std::unique_ptr<Device> make_simulated_session_device(const std::string& id, std::uint64_t seed, const std::filesystem::path& content) {
    if (id == "wiimote.0") {
        const wiimote::WiimoteConfig config = wiimote_config(content);
        return wiimote::make_simulated_wiimote(config, wiimote::make_demo_remote(config, device_seed(seed, id)));
    }
    if (id == "gpio.extinguisher") return make_simulated_gpio_extinguisher(device_seed(seed, id), gpio_config(content));
    if (id == "kinect.0") return make_synthetic_kinect(id, device_seed(seed, id));  // rendered by the engine (docs/depth.md)
    try {
        return make_simulated_device(id, seed);
    } catch (const std::invalid_argument&) {
        std::string known;
        for (const auto& n : simulated_session_devices()) known += (known.empty() ? "" : ", ") + n;
        throw std::invalid_argument("unknown simulated device '" + id + "' (there are: " + known + ")");
    }
}

std::unique_ptr<Device> make_live_driver(const std::string& id, const std::filesystem::path& content) {
    if (id == "wiimote.0") return wiimote::make_hidapi_wiimote(wiimote_config(content));
    if (id == "gpio.extinguisher") return make_gpio_extinguisher(gpio_config(content));
    if (id == "kinect.0") return make_live_depth_camera(id, kinect_config(content));  // V4L2 or OpenNI2, as the config says
    return nullptr;
}

}  // namespace cave
