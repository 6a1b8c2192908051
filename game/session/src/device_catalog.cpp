#include "cave/session/device_catalog.hpp"

#include <GLFW/glfw3.h>

#include <algorithm>
#include <cstdlib>
#include <stdexcept>

#include "cave/core/hash.hpp"
#include "cave/core/rng.hpp"
#include "cave/glfw_input/glfw_devices.hpp"
#include "cave/gpio/gpio_extinguisher.hpp"
#include "cave/hal/depth_frame_pool.hpp"
#include "cave/hal/simulated_devices.hpp"
#include "cave/sim_devices/board_sweep_session.hpp"
#include "cave/sim_devices/synthetic_kinect_device.hpp"
#include "cave/tracker/dtrack.hpp"
#include "cave/tracker/natnet.hpp"
#include "cave/tracker/vrpn.hpp"

namespace cave {

namespace {

int gamepad_index(const std::string& id) { return std::atoi(id.c_str() + std::string_view("gamepad.").size()); }

// Live factories.
std::unique_ptr<Device> live_keyboard(const std::string&, const DeviceContext& c) { return make_glfw_keyboard(c.window); }
std::unique_ptr<Device> live_mouse(const std::string&, const DeviceContext& c) { return make_glfw_mouse(c.window); }
std::unique_ptr<Device> live_gamepad(const std::string& id, const DeviceContext&) { return make_glfw_gamepad(gamepad_index(id)); }
std::unique_ptr<Device> live_wiimote(const std::string&, const DeviceContext& c) { return wiimote::make_hidapi_wiimote(wiimote_config(c.content)); }
std::unique_ptr<Device> live_gpio(const std::string&, const DeviceContext& c) { return make_gpio_extinguisher(gpio_config(c.content)); }
std::unique_ptr<Device> live_depth(const std::string& id, const DeviceContext& c) {
    return make_live_depth_camera(id, kinect_config(c.content, id));  // V4L2 or OpenNI2, as the config says
}
std::unique_ptr<Device> live_dtrack(const std::string& id, const DeviceContext& c) {
    const auto file = c.content / "devices" / "dtrack.json";
    return make_dtrack_tracker(id, std::filesystem::exists(file) ? load_dtrack_config(file) : DTrackOptions{});
}
std::unique_ptr<Device> live_natnet(const std::string& id, const DeviceContext& c) {
    const auto file = c.content / "devices" / "natnet.json";
    natnet::Options defaults;
    defaults.body_id = 1;
    return natnet::make_tracker(id, std::filesystem::exists(file) ? natnet::load_config(file) : defaults);
}
std::unique_ptr<Device> live_vrpn(const std::string& id, const DeviceContext& c) {
    const auto file = c.content / "devices" / "vrpn.json";
    return vrpn::make_tracker(id, std::filesystem::exists(file) ? vrpn::load_config(file) : vrpn::Options{});
}

// Simulated factories.
std::unique_ptr<Device> simulated_wiimote(const std::string& id, const DeviceContext& c) {
    const wiimote::WiimoteConfig config = wiimote_config(c.content);
    return wiimote::make_simulated_wiimote(config, wiimote::make_demo_remote(config, device_seed(c.seed, id)));
}
std::unique_ptr<Device> simulated_gpio(const std::string& id, const DeviceContext& c) {
    return make_simulated_gpio_extinguisher(device_seed(c.seed, id), gpio_config(c.content));
}
std::unique_ptr<Device> simulated_kinect(const std::string& id, const DeviceContext& c) {
    // Rendered by the engine (docs/depth.md): kinect.0 at the paper's mount, another where its config says.
    return make_synthetic_kinect(id, device_seed(c.seed, id), id == "kinect.0" ? paper_kinect_mount() : kinect_config(c.content, id).tracker.pose);
}
std::unique_ptr<Device> simulated_head(const std::string& id, const DeviceContext& c) { return make_simulated_device(id, c.seed); }
std::unique_ptr<Device> simulated_board(const std::string& id, const DeviceContext& c) {
    return make_simulated_board_tracker(id, std::make_shared<const BoardSweepScript>(make_board_sweep_script(c.seed, paper_kinect_mount())));
}

// In this order the lists and texts name them; the simulated default set keeps the order
// the bundled recordings were made in (wiimote.0, kinect.0, head.0, gpio.extinguisher).
const std::vector<DeviceEntry> catalog = {
    {"keyboard", "keyboard", "GLFW", nullptr, "the keyboard, typed into the session's window", nullptr, live_keyboard, nullptr, false, true, false},
    {"mouse", "mouse", "GLFW", nullptr, "the mouse, moved and clicked in the session's window", nullptr, live_mouse, nullptr, false, true, false},
    {"gamepad.N", "gamepad", "GLFW", nullptr, "gamepad N, in GLFW's standard (Xbox 360) layout", nullptr, live_gamepad, nullptr, false, true, false},
    {"wiimote.0", "wiimote", "hidapi", "devices/wiimote.json", "the Wii remote + Nunchuk on the extinguisher (hidraw)",
     "the real driver over a simulated remote's report bytes", live_wiimote, simulated_wiimote, true, false, false},
    {"kinect.0", "depth_camera", "V4L2 or OpenNI2", "devices/kinect.json", "the CAVE's depth camera at the paper's mount (V4L2 or OpenNI2)",
     "what the camera would see, rendered by the engine", live_depth, simulated_kinect, true, false, true},
    {"kinect.1", "depth_camera", "V4L2 or OpenNI2", "devices/kinect-1.json", "a second depth camera (kinect-1.json), fused with kinect.0",
     "rendered from where kinect-1.json puts it", live_depth, simulated_kinect, false, false, true},
    {"head.0", "head_tracker", nullptr, nullptr, nullptr, "a head tracker's poses: a trainee swaying and looking about", nullptr, simulated_head,
     true, false, false},
    {"gpio.extinguisher", "gpio", "libgpiod", "devices/gpio-extinguisher.json", "the extinguisher's pin and lever switches (libgpiod)",
     "bouncing contacts through the real debounce", live_gpio, simulated_gpio, true, false, false},
    {"dtrack.0", "tracker", "UDP (ART DTrack)", "devices/dtrack.json", "an ART DTrack body over UDP: the tracked glasses, or the board", nullptr,
     live_dtrack, nullptr, false, false, false},
    {"natnet.0", "tracker", "UDP (OptiTrack NatNet)", "devices/natnet.json",
     "an OptiTrack Motive rigid body over NatNet: the tracked glasses, or the board", nullptr, live_natnet, nullptr, false, false, false},
    {"vrpn.0", "tracker", "TCP (VRPN)", "devices/vrpn.json", "a VRPN tracker's sensor (Tracker0@host): the tracked glasses, or the board", nullptr,
     live_vrpn, nullptr, false, false, false},
    {"board.0", "board_tracker", nullptr, nullptr, nullptr, "a tracked checkerboard swept through kinect.0's view (calibrate-depth)", nullptr,
     simulated_board, false, false, false},
};

bool wanted(const DeviceEntry& e, DeviceFilter filter) {
    switch (filter) {
        case DeviceFilter::live: return e.live();
        case DeviceFilter::live_hardware: return e.live() && !e.glfw;
        case DeviceFilter::simulated: return e.simulated();
    }
    return false;
}

// Counts what a device delivers (a network tracker's first datagram says it is there).
class CountingSink final : public SampleSink {
public:
    void emit(std::uint16_t, Sample&) override { ++samples; }
    void emit_recorded(std::uint16_t, Sample&) override { ++samples; }
    DepthFramePool& depth_pool() override { return pool_; }
    void count_dropped(std::uint64_t) override {}
    std::uint64_t samples = 0;

private:
    DepthFramePool pool_{2, 640, 480};
};

DevicePresence probe_glfw(const std::string& id, const DeviceEntry& e) {
    if (!glfwInit()) {
        const char* display = std::getenv("DISPLAY");
        return {false, std::string("no display: GLFW cannot start (") +
                           (display && *display ? "DISPLAY=" + std::string(display) : "DISPLAY is not set") + ")"};
    }
    DevicePresence p{true, ""};
    if (std::string_view(e.kind) == "gamepad" && !glfwJoystickPresent(gamepad_index(id)))
        p = {false, "no joystick at GLFW index " + std::to_string(gamepad_index(id))};
    glfwTerminate();
    return p;
}

}  // namespace

const std::vector<DeviceEntry>& device_catalog() { return catalog; }

const DeviceEntry* find_device(std::string_view id) {
    for (const DeviceEntry& e : catalog) {
        const std::string_view name = e.id;
        if (name == id) return &e;
        // A numbered family: "gamepad.N" holds gamepad.0, gamepad.1, ...
        if (name.ends_with(".N") && id.size() > name.size() - 1 && id.substr(0, name.size() - 1) == name.substr(0, name.size() - 1) &&
            std::all_of(id.begin() + static_cast<std::ptrdiff_t>(name.size() - 1), id.end(), [](char ch) { return ch >= '0' && ch <= '9'; }))
            return &e;
    }
    return nullptr;
}

std::string device_ids(DeviceFilter filter) {
    std::string out;
    for (const DeviceEntry& e : catalog)
        if (wanted(e, filter)) out += (out.empty() ? "" : ", ") + std::string(e.id);
    return out;
}

std::string device_usage(DeviceFilter filter, std::size_t indent, std::size_t width) {
    std::size_t id_width = 0;
    for (const DeviceEntry& e : catalog)
        if (wanted(e, filter)) id_width = std::max(id_width, std::string_view(e.id).size());
    std::string out;
    for (const DeviceEntry& e : catalog) {
        if (!wanted(e, filter)) continue;
        std::string line = std::string(indent, ' ') + e.id + std::string(id_width + 2 - std::string_view(e.id).size(), ' ');
        const std::size_t hang = line.size();
        const std::string help = filter == DeviceFilter::simulated ? e.simulated_help : e.help;
        std::size_t column = line.size();
        std::size_t start = 0;
        while (start < help.size()) {
            std::size_t end = help.find(' ', start);
            if (end == std::string::npos) end = help.size();
            const std::string word = help.substr(start, end - start);
            if (column + 1 + word.size() > width && column > hang) {
                line += "\n" + std::string(hang, ' ');
                column = hang;
            } else if (column > hang) {
                line += ' ';
                ++column;
            }
            line += word;
            column += word.size();
            start = end + 1;
        }
        out += line + "\n";
    }
    return out;
}

std::vector<std::unique_ptr<Device>> make_live_devices(const std::vector<std::string>& ids, const std::filesystem::path& content,
                                                       const HeadTrackedCameras& track_heads) {
    DeviceContext context;
    context.content = content;
    std::vector<std::unique_ptr<Device>> out;
    for (const std::string& id : ids) {
        const DeviceEntry* e = find_device(id);
        if (!e || !e->live() || e->glfw)
            throw std::invalid_argument("no live driver for '" + id + "' (" + device_ids(DeviceFilter::live_hardware) + ")");
        std::unique_ptr<Device> d = e->make_live(id, context);
        if (const auto it = track_heads.find(id); it != track_heads.end()) d = std::make_unique<HeadTrackingDevice>(std::move(d), it->second);
        out.push_back(std::move(d));
    }
    return out;
}

std::vector<std::unique_ptr<Device>> make_window_devices(GLFWwindow* window) {
    std::vector<std::unique_ptr<Device>> out;
    out.push_back(make_glfw_keyboard(window));
    out.push_back(make_glfw_mouse(window));
    out.push_back(make_glfw_gamepad(0));
    out.push_back(make_glfw_gamepad(1));  // a second person's (the water-supply drill)
    return out;
}

std::vector<std::string> default_simulated_devices() {
    std::vector<std::string> ids;
    for (const DeviceEntry& e : catalog)
        if (e.simulated_by_default) ids.push_back(e.id);
    return ids;
}

std::vector<std::unique_ptr<Device>> make_simulated_devices(const std::vector<std::string>& ids, std::uint64_t seed,
                                                            const std::filesystem::path& content) {
    DeviceContext context;
    context.content = content;
    context.seed = seed;
    // A board among them: one sweep, which its tracker reports and the cameras show.
    std::shared_ptr<const BoardSweepScript> sweep;
    if (std::find(ids.begin(), ids.end(), "board.0") != ids.end())
        sweep = std::make_shared<const BoardSweepScript>(make_board_sweep_script(seed, paper_kinect_mount()));
    std::vector<std::unique_ptr<Device>> out;
    for (const std::string& id : ids) {
        const DeviceEntry* e = find_device(id);
        if (!e || !e->simulated())
            throw std::invalid_argument("unknown simulated device '" + id + "' (there are: " + device_ids(DeviceFilter::simulated) + ")");
        if (sweep && id == "board.0") out.push_back(make_simulated_board_tracker(id, sweep));
        else if (sweep && is_depth_camera(id))
            out.push_back(make_synthetic_kinect(id, device_seed(seed, id),
                                                id == "kinect.0" ? paper_kinect_mount() : kinect_config(content, id).tracker.pose, sweep));
        else out.push_back(e->make_simulated(id, context));
    }
    return out;
}

DevicePresence probe_device(const std::string& id, const DeviceContext& context) {
    const DeviceEntry* e = find_device(id);
    if (!e) return {false, "not a device this build knows"};
    if (!e->live()) return {false, "simulated only (cave record --simulate)"};
    if (e->glfw) return probe_glfw(id, *e);
    std::unique_ptr<Device> device;
    try {
        device = e->make_live(id, context);
    } catch (const std::exception& ex) {
        return {false, ex.what()};  // its config is missing or bad
    }
    std::string error;
    if (!device->connect(error)) return {false, error};
    DevicePresence p{true, ""};
    if (std::string_view(e->kind) == "tracker") {
        // A network tracker's socket opens with no sender on the wire: it is there once it speaks.
        CountingSink sink;
        constexpr Nanoseconds wait = 500'000'000;
        for (Nanoseconds waited = 0; sink.samples == 0 && waited < wait; waited += 100'000'000) {
            const ReadResult r = device->read(sink, 0, 100'000'000);
            if (r.status == ReadStatus::lost) {
                p = {false, r.error};
                break;
            }
        }
        if (p.present && sink.samples == 0) p = {false, "no tracker output within 0.5 s (is the tracker sending to this machine?)"};
    }
    device->disconnect();
    return p;
}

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

const std::vector<HeadPoseTracker>& head_trackers() {
    static const std::vector<HeadPoseTracker> trackers = {
        {"dtrack", "dtrack.0", "an ART DTrack tracker's body"},
        {"natnet", "natnet.0", "an OptiTrack Motive rigid body (NatNet)"},
        {"vrpn", "vrpn.0", "a VRPN tracker's sensor"},
    };
    return trackers;
}

const HeadPoseTracker* find_head_tracker(std::string_view source) {
    for (const HeadPoseTracker& t : head_trackers())
        if (source == t.source) return &t;
    return nullptr;
}

void follow_tracker_head(ActionMapConfig& actions, const HeadPoseTracker& tracker) {
    actions.head.channel = std::string(tracker.device) + ".pose";
    actions.head.more_channels.clear();
}

bool is_depth_camera(const std::string& id) {
    const DeviceEntry* e = find_device(id);
    return e && e->tracks_head;
}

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

}  // namespace cave
