// `cave display-check`: what a display rig asks of this machine's windowing system and GPU,
// and what is there -- for an installer fitting the engine to a site's projectors before a
// session, and what a session would otherwise only say when it falls back.
#include <iostream>

#include "cave/core/config.hpp"
#include "cave/display/monitor_outputs.hpp"
#include "cave/options/args.hpp"
#include "cave/render/context.hpp"
#include "cave/render/window.hpp"
#include "commands.hpp"

namespace cave {

namespace {

constexpr const char* display_check_usage = R"(usage: cave display-check [--display FILE] [--json]

Opens a small window and reports, for this machine's display and GPU:
- the monitors (projector outputs) the windowing system has: name, place, mode;
- with --display: each screen's "monitor", and whether it is there;
- quad-buffer stereo: whether the GPU presents two image layers to a window (the surface's
  maxImageArrayLayers >= 2, as NVIDIA workstation drivers do), and whether the display asks
  for it ("stereo": {"mode": "quad_buffer"}; without it a session shows mono);
- the hardware swap barrier (VK_NV_present_barrier) for a render cluster's wall windows:
  offered by the device and the window's surface, or why not (the walls then keep the MPI
  swap barrier alone).
Exit status 1 when the display asks for something that is not there (a monitor, quad-buffer
stereo), 0 otherwise. Needs a display (DISPLAY).

options:
  --display FILE   a display configuration (content/displays/*.json)
  --json           print {"device", "monitors": [...], "screens": [{"name", "monitor",
                   "present"}], "quad_buffer": {"asked", "offered", "max_image_array_layers",
                   "reason"}, "present_barrier": {"offered", "reason"}, "ok"}
  -h, --help       this text
)";

Json reason_or_null(const std::string& why) { return why.empty() ? Json(nullptr) : Json(why); }

}  // namespace

int cmd_display_check(const std::vector<std::string>& argv) {
    const cli::Args args(argv, {{"display"}, {"help", "json"}, 0});
    if (args.flag("help")) {
        std::cout << display_check_usage;
        return 0;
    }
    std::optional<DisplayConfig> display;
    if (auto file = args.value("display")) display = load_display_config(*file);  // ConfigError: exit 1

    GlfwLibrary glfw;  // RenderError without a display: exit 1
    const std::vector<MonitorInfo> monitors = glfw.monitors();
    GpuOptions gpu_options;
    gpu_options.instance_extensions = GlfwLibrary::required_instance_extensions();
    gpu_options.want_swapchain = true;
    gpu_options.want_present_barrier = true;
    GpuContext gpu(gpu_options);
    WindowOptions window_options;
    window_options.width = 64;
    window_options.height = 64;
    window_options.title = "cave display-check";
    window_options.resizable = false;
    window_options.quad_buffer = true;
    window_options.present_barrier = true;
    const Window window(gpu, window_options);

    bool ok = true;
    Json monitor_list = Json::array();
    for (std::size_t i = 0; i < monitors.size(); ++i) {
        const MonitorInfo& m = monitors[i];
        monitor_list.push_back({{"index", i},
                                {"name", m.name},
                                {"x", m.desktop.x},
                                {"y", m.desktop.y},
                                {"width", m.desktop.width},
                                {"height", m.desktop.height},
                                {"primary", m.primary}});
    }
    Json screens = Json::array();
    std::vector<std::string> problems;
    if (display)
        for (const Screen& s : display->screens) {
            const bool present = !s.monitor || find_monitor(*s.monitor, monitors);
            if (!present) {
                ok = false;
                problems.push_back("screen \"" + s.name + "\" names monitor " + s.monitor->text() + ", which is not there");
            }
            screens.push_back({{"name", s.name}, {"monitor", s.monitor ? Json(s.monitor->text()) : Json(nullptr)}, {"present", present}});
        }
    const bool quad_asked = display && display->stereo == StereoMode::quad_buffer;
    if (quad_asked && !window.quad_buffer()) {
        ok = false;
        problems.push_back("the display asks for quad-buffer stereo: " + window.quad_buffer_missing() + " (a session shows mono)");
    }
    const Json report = {{"device", gpu.device_name()},
                         {"monitors", monitor_list},
                         {"screens", screens},
                         {"quad_buffer",
                          {{"asked", quad_asked},
                           {"offered", window.quad_buffer()},
                           {"max_image_array_layers", window.max_image_array_layers()},
                           {"reason", reason_or_null(window.quad_buffer_missing())}}},
                         {"present_barrier", {{"offered", window.present_barrier()}, {"reason", reason_or_null(window.present_barrier_missing())}}},
                         {"ok", ok}};
    if (args.flag("json")) {
        std::cout << report.dump(2) << "\n";
        return ok ? 0 : 1;
    }
    std::cout << "cave display-check: " << gpu.device_name() << "\n  monitors: " << describe_monitors(monitors) << "\n";
    if (display)
        for (const Json& s : screens)
            std::cout << "  screen " << s["name"].get<std::string>() << ": "
                      << (s["monitor"].is_null()
                              ? std::string("no monitor named (the session's window)")
                              : "monitor " + s["monitor"].get<std::string>() + (s["present"].get<bool>() ? ", there" : ", NOT THERE"))
                      << "\n";
    std::cout << "  quad-buffer stereo: "
              << (window.quad_buffer() ? "offered (maxImageArrayLayers " + std::to_string(window.max_image_array_layers()) + ")"
                                       : "not offered: " + window.quad_buffer_missing())
              << (quad_asked ? " -- the display asks for it" : "") << "\n";
    std::cout << "  hardware swap barrier: "
              << (window.present_barrier() ? "offered (VK_NV_present_barrier)" : "not offered: " + window.present_barrier_missing()) << "\n";
    for (const std::string& p : problems) std::cout << "  problem: " << p << "\n";
    return ok ? 0 : 1;
}

}  // namespace cave
