#include "session_devices.hpp"

#include <algorithm>
#include <stdexcept>

#include "board_sweep_session.hpp"

#include "cave/core/hash.hpp"
#include "cave/gpio/gpio_config.hpp"
#include "cave/gpio/gpio_extinguisher.hpp"
#include "cave/hal/simulated_devices.hpp"
#include "synthetic_kinect_device.hpp"
#include "cave/depth/head_tracking_device.hpp"
#include "cave/tracker/dtrack.hpp"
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

void follow_kinect_head(ActionMapConfig& actions, bool second_camera) {
    actions.head.channel = "kinect.0.head";
    actions.head.more_channels.clear();
    if (second_camera) actions.head.more_channels.push_back("kinect.1.head");
    actions.head.min_confidence = 0.0f;
}

void follow_dtrack_head(ActionMapConfig& actions) {
    actions.head.channel = "dtrack.0.pose";
    actions.head.more_channels.clear();
}

bool is_kinect(const std::string& id) { return id == "kinect.0" || id == "kinect.1"; }

KinectHeadConfig kinect_config(const std::filesystem::path& content, const std::string& id) {
    if (id == "kinect.0") {
        const auto file = content / "devices" / "kinect.json";
        return std::filesystem::exists(file) ? load_kinect_head_config(file) : KinectHeadConfig{};
    }
    // A second camera has no sensible default pose: it must say where it is.
    const auto file = content / "devices" / ("kinect-" + id.substr(id.find('.') + 1) + ".json");
    if (!std::filesystem::exists(file)) throw std::runtime_error(id + " needs its config " + file.string() + " (at least its \"pose\")");
    return load_kinect_head_config(file);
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
    if (id == "kinect.0") return make_synthetic_kinect(id, device_seed(seed, id), paper_kinect_mount());  // rendered by the engine (docs/depth.md)
    if (id == "kinect.1") return make_synthetic_kinect(id, device_seed(seed, id), kinect_config(content, id).tracker.pose);  // where its config says
    try {
        return make_simulated_device(id, seed);
    } catch (const std::invalid_argument&) {
        std::string known;
        for (const auto& n : simulated_session_devices()) known += (known.empty() ? "" : ", ") + n;
        known += "; and kinect.1, a second camera, and board.0, a tracked checkerboard for cave calibrate-depth";
        throw std::invalid_argument("unknown simulated device '" + id + "' (there are: " + known + ")");
    }
}

std::vector<std::unique_ptr<Device>> make_simulated_session_devices(const std::vector<std::string>& ids, std::uint64_t seed,
                                                                    const std::filesystem::path& content) {
    std::shared_ptr<const BoardSweepScript> sweep;
    if (std::find(ids.begin(), ids.end(), "board.0") != ids.end())
        sweep = std::make_shared<const BoardSweepScript>(make_board_sweep_script(seed, paper_kinect_mount()));
    std::vector<std::unique_ptr<Device>> out;
    for (const std::string& id : ids) {
        if (id == "board.0") out.push_back(make_simulated_board_tracker(id, sweep));
        else if (sweep && id == "kinect.0") out.push_back(make_synthetic_kinect(id, device_seed(seed, id), paper_kinect_mount(), sweep));
        else if (sweep && id == "kinect.1") out.push_back(make_synthetic_kinect(id, device_seed(seed, id), kinect_config(content, id).tracker.pose, sweep));
        else out.push_back(make_simulated_session_device(id, seed, content));
    }
    return out;
}

std::unique_ptr<Device> make_live_driver(const std::string& id, const std::filesystem::path& content) {
    if (id == "wiimote.0") return wiimote::make_hidapi_wiimote(wiimote_config(content));
    if (id == "gpio.extinguisher") return make_gpio_extinguisher(gpio_config(content));
    if (is_kinect(id)) return make_live_depth_camera(id, kinect_config(content, id));  // V4L2 or OpenNI2, as the config says
    if (id == "dtrack.0") {  // an ART tracker's UDP output (a tracked checkerboard for calibrate-depth)
        const auto file = content / "devices" / "dtrack.json";
        return make_dtrack_tracker(id, std::filesystem::exists(file) ? load_dtrack_config(file) : DTrackOptions{});
    }
    return nullptr;
}

}  // namespace cave
