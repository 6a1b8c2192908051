// The windows of a windowed session (plan_windows): one, as always; one per projector's
// monitor when the display's screens name them (`cave run --window --fullscreen`, the
// cluster's --wall-windows); or one borderless window over every monitor (--span).
#include <string>

#include "cave/core/log.hpp"
#include "session_internals.hpp"

namespace cave {

namespace {

std::vector<std::string> names_of(const DisplayConfig& d, const std::vector<std::size_t>& screens) {
    std::vector<std::string> out;
    for (std::size_t s : screens) out.push_back(d.screens[s].name);
    return out;
}

bool contains(const PixelRect& r, std::int32_t x, std::int32_t y) {
    return x >= r.x && y >= r.y && x < r.x + static_cast<std::int32_t>(r.width) && y < r.y + static_cast<std::int32_t>(r.height);
}

std::string joined(const std::vector<std::string>& names) {
    std::string out;
    for (const std::string& n : names) out += (out.empty() ? "" : ", ") + n;
    return out;
}

}  // namespace

std::vector<WindowLayout> plan_windows(const RenderSettings& s, const GlfwLibrary& glfw, const std::vector<std::string>* only,
                                       PixelRect only_bounds) {
    WindowLayout base;
    base.options.width = s.width;
    base.options.height = s.height;
    base.options.vsync = s.vsync;
    base.options.fullscreen = s.fullscreen;
    base.options.title = "cave";
    base.options.quad_buffer = s.display && s.display->stereo == StereoMode::quad_buffer;
    base.options.present_barrier = only != nullptr;  // a render cluster's wall window
    if (only) {
        base.screens = *only;
        base.bounds = only_bounds;
    }
    const DisplayConfig* d = s.display ? &*s.display : nullptr;
    if (s.span) {
        const std::vector<MonitorInfo> monitors = glfw.monitors();
        if (monitors.empty()) throw MonitorError("--span: the windowing system reports no monitor");
        base.options.span = desktop_bounds(monitors);
        if (d && base.screens.empty()) {  // the whole output, scaled to the desktop if it is another size
            for (const Screen& screen : d->screens) base.screens.push_back(screen.name);
            base.bounds = {0, 0, d->width, d->height};
            if (d->width != base.options.span->width || d->height != base.options.span->height)
                log_warn("render", "--span: display \"{}\" is {}x{}, the desktop {}x{}: drawn scaled to it", d->name, d->width, d->height,
                         base.options.span->width, base.options.span->height);
        }
        return {base};
    }
    const bool named = d && std::any_of(d->screens.begin(), d->screens.end(),
                                        [&](const Screen& screen) { return screen.monitor && (!only || base.shows(screen.name)); });
    if (!named || !(s.fullscreen || only)) return {base};

    const std::vector<MonitorInfo> monitors = glfw.monitors();
    const MonitorPlan plan = plan_monitor_outputs(*d, monitors);  // MonitorError: a monitor that is not there
    if (only) {
        // A render cluster's rank: its wall window, full screen on the monitor its screens name.
        std::optional<std::size_t> monitor;
        for (const MonitorOutput& o : plan.outputs)
            for (std::size_t screen : o.screens) {
                if (!base.shows(d->screens[screen].name)) continue;
                if (monitor && *monitor != o.monitor)
                    throw MonitorError("this rank's screens (" + joined(*only) + ") name more than one monitor: a rank shows one window");
                monitor = o.monitor;
            }
        for (std::size_t screen : plan.unplaced)
            if (base.shows(d->screens[screen].name))
                throw MonitorError("screen \"" + d->screens[screen].name + "\" names no monitor, but this rank's other screens do");
        base.options.monitor = monitor;
        base.options.title = "cave - " + joined(*only);
        return {base};
    }
    std::vector<WindowLayout> layouts;
    for (const MonitorOutput& o : plan.outputs) {
        WindowLayout l = base;
        l.options.monitor = o.monitor;
        l.screens = names_of(*d, o.screens);
        l.bounds = o.bounds;
        l.options.title = "cave - " + joined(l.screens);
        layouts.push_back(std::move(l));
    }
    if (!plan.unplaced.empty()) {  // screens naming no monitor: an ordinary window of their own
        WindowLayout l = base;
        l.options.fullscreen = false;
        l.screens = names_of(*d, plan.unplaced);
        l.bounds = d->screens[plan.unplaced.front()].viewport;
        for (std::size_t screen : plan.unplaced) {
            const PixelRect& v = d->screens[screen].viewport;
            const std::int32_t x1 = std::max(l.bounds.x + static_cast<std::int32_t>(l.bounds.width), v.x + static_cast<std::int32_t>(v.width));
            const std::int32_t y1 = std::max(l.bounds.y + static_cast<std::int32_t>(l.bounds.height), v.y + static_cast<std::int32_t>(v.height));
            l.bounds.x = std::min(l.bounds.x, v.x);
            l.bounds.y = std::min(l.bounds.y, v.y);
            l.bounds.width = static_cast<std::uint32_t>(x1 - l.bounds.x);
            l.bounds.height = static_cast<std::uint32_t>(y1 - l.bounds.y);
        }
        l.options.width = l.bounds.width;
        l.options.height = l.bounds.height;
        l.options.title = "cave - " + joined(l.screens);
        layouts.push_back(std::move(l));
    }
    // The HUD, keyboard and mouse go with the window showing the output's middle (a CAVE's
    // front wall), which is "cave" to the windowing system.
    const auto middle = std::find_if(layouts.begin(), layouts.end(), [&](const WindowLayout& l) {
        return contains(l.bounds, static_cast<std::int32_t>(d->width / 2), static_cast<std::int32_t>(d->height / 2));
    });
    if (middle != layouts.end()) std::rotate(layouts.begin(), middle, middle + 1);
    layouts.front().options.title = "cave";
    for (const WindowLayout& l : layouts)
        log_info(
            "render", "window \"{}\" on {}: {}", l.options.title,
            l.options.monitor ? "monitor " + std::to_string(*l.options.monitor) + " \"" + monitors[*l.options.monitor].name + "\"" : "the desktop",
            joined(l.screens));
    return layouts;
}

std::shared_ptr<WarpPass> make_warp_pass(GpuContext& gpu, VkFormat format, const RenderSettings& settings, const WindowLayout* layout,
                                         VkExtent2D size) {
    if (!settings.display) return nullptr;
    const DisplayConfig& d = *settings.display;
    if (std::none_of(d.screens.begin(), d.screens.end(), [](const Screen& s) { return s.correction.has_value(); })) return nullptr;
    std::map<std::string, ScreenCorrection> corrections = load_screen_corrections(d);  // ConfigError: the file and field
    std::vector<WarpPass::Screen> screens;
    for (const Screen& s : d.screens) {
        if (layout && !layout->screens.empty() && !layout->shows(s.name)) continue;
        WarpPass::Screen w;
        w.viewport = layout && !layout->screens.empty() ? place_in_window(s.viewport, layout->bounds, size.width, size.height) : s.viewport;
        if (auto it = corrections.find(s.name); it != corrections.end()) w.correction = std::move(it->second);
        screens.push_back(std::move(w));
    }
    log_info("render", "projector correction: {} screen(s) through the warp and blend pass", screens.size());
    return std::make_shared<WarpPass>(gpu, format, std::move(screens));
}

}  // namespace cave
