#pragma once
// Which screens of a display rig go to which monitor (projector output), as a CAVE's
// installer names them ("monitor" in a screen of the display config): one borderless
// full-screen window per monitor, showing the screens that name it, each drawn where its
// viewport sits within their bounds, scaled to the monitor's mode.
#include <cstddef>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "cave/core/monitor.hpp"
#include "cave/display/display_config.hpp"

namespace cave {

// A screen names a monitor that is not there (the message names the screen and lists the
// monitors there are).
class MonitorError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

struct MonitorOutput {
    std::size_t monitor = 0;  // into the monitors planned over
    std::vector<std::size_t> screens;  // into the display's screens, in their order
    PixelRect bounds;  // of those screens' viewports in the display's output
};

struct MonitorPlan {
    std::vector<MonitorOutput> outputs;  // in the order of their first screen
    std::vector<std::size_t> unplaced;  // screens naming no monitor (shown in an ordinary window)
};

// Throws MonitorError for a screen naming a monitor that is not among `monitors`.
MonitorPlan plan_monitor_outputs(const DisplayConfig& display, std::span<const MonitorInfo> monitors);

// The monitor a reference names, or none.
const MonitorInfo* find_monitor(const MonitorRef& ref, std::span<const MonitorInfo> monitors, std::size_t* index = nullptr);

// "0 \"DUMMY0\" 1024x768+0+0 (primary), 1 \"DUMMY1\" 1024x768+1024+0" (or "none").
std::string describe_monitors(std::span<const MonitorInfo> monitors);

// The union of the monitors' desktop rectangles (one window over several: the paper's
// single 3072x768 desktop over three projectors).
PixelRect desktop_bounds(std::span<const MonitorInfo> monitors);

// A viewport of the output moved into an output window showing `bounds` at `size` pixels.
PixelRect place_in_window(const PixelRect& viewport, const PixelRect& bounds, std::uint32_t width, std::uint32_t height);

}  // namespace cave
