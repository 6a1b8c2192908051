#include "cave/display/monitor_outputs.hpp"

#include <algorithm>
#include <cmath>

namespace cave {

namespace {

PixelRect union_of(const PixelRect& a, const PixelRect& b) {
    const std::int32_t x0 = std::min(a.x, b.x), y0 = std::min(a.y, b.y);
    const std::int32_t x1 = std::max(a.x + static_cast<std::int32_t>(a.width), b.x + static_cast<std::int32_t>(b.width));
    const std::int32_t y1 = std::max(a.y + static_cast<std::int32_t>(a.height), b.y + static_cast<std::int32_t>(b.height));
    return {x0, y0, static_cast<std::uint32_t>(x1 - x0), static_cast<std::uint32_t>(y1 - y0)};
}

std::string geometry(const PixelRect& r) {
    const auto signed_offset = [](std::int32_t v) { return (v < 0 ? "-" : "+") + std::to_string(std::abs(v)); };
    return std::to_string(r.width) + "x" + std::to_string(r.height) + signed_offset(r.x) + signed_offset(r.y);
}

}  // namespace

const MonitorInfo* find_monitor(const MonitorRef& ref, std::span<const MonitorInfo> monitors, std::size_t* index) {
    for (std::size_t i = 0; i < monitors.size(); ++i) {
        if (ref.name.empty() ? i == ref.index : monitors[i].name == ref.name) {
            if (index) *index = i;
            return &monitors[i];
        }
    }
    return nullptr;
}

std::string describe_monitors(std::span<const MonitorInfo> monitors) {
    if (monitors.empty()) return "none";
    std::string out;
    for (std::size_t i = 0; i < monitors.size(); ++i) {
        const MonitorInfo& m = monitors[i];
        out += (i ? ", " : "") + std::to_string(i) + " \"" + m.name + "\" " + geometry(m.desktop) + (m.primary ? " (primary)" : "");
    }
    return out;
}

MonitorPlan plan_monitor_outputs(const DisplayConfig& display, std::span<const MonitorInfo> monitors) {
    MonitorPlan plan;
    for (std::size_t s = 0; s < display.screens.size(); ++s) {
        const Screen& screen = display.screens[s];
        if (!screen.monitor) {
            plan.unplaced.push_back(s);
            continue;
        }
        std::size_t m = 0;
        if (!find_monitor(*screen.monitor, monitors, &m))
            throw MonitorError("screen \"" + screen.name + "\" of display \"" + display.name + "\" names monitor " + screen.monitor->text() +
                               ", which is not there; the monitors here: " + describe_monitors(monitors));
        auto it = std::find_if(plan.outputs.begin(), plan.outputs.end(), [&](const MonitorOutput& o) { return o.monitor == m; });
        if (it == plan.outputs.end()) {
            plan.outputs.push_back({m, {}, screen.viewport});
            it = plan.outputs.end() - 1;
        }
        it->screens.push_back(s);
        it->bounds = union_of(it->bounds, screen.viewport);
    }
    return plan;
}

PixelRect desktop_bounds(std::span<const MonitorInfo> monitors) {
    if (monitors.empty()) return {};
    PixelRect r = monitors.front().desktop;
    for (const MonitorInfo& m : monitors.subspan(1)) r = union_of(r, m.desktop);
    return r;
}

PixelRect place_in_window(const PixelRect& v, const PixelRect& bounds, std::uint32_t width, std::uint32_t height) {
    if (bounds.width == width && bounds.height == height) return {v.x - bounds.x, v.y - bounds.y, v.width, v.height};  // 1:1, exactly
    const double sx = static_cast<double>(width) / bounds.width, sy = static_cast<double>(height) / bounds.height;
    const auto x0 = std::lround((v.x - bounds.x) * sx), y0 = std::lround((v.y - bounds.y) * sy);
    const auto x1 = std::lround((v.x - bounds.x + static_cast<double>(v.width)) * sx),
               y1 = std::lround((v.y - bounds.y + static_cast<double>(v.height)) * sy);
    return {static_cast<std::int32_t>(x0), static_cast<std::int32_t>(y0), static_cast<std::uint32_t>(x1 - x0), static_cast<std::uint32_t>(y1 - y0)};
}

}  // namespace cave
