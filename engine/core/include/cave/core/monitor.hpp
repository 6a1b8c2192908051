#pragma once
// A monitor (a projector's output) as the windowing system reports it: its name ("DP-1",
// "HDMI-A-0"; Xvfb's single output is "screen"), and where its current mode puts it on the
// desktop, in pixels. The display rig plans which screens go to which monitor from these
// (cave/display/monitor_outputs.hpp); the window code lists them (GlfwLibrary::monitors).
#include <cstdint>
#include <string>

#include "cave/core/view.hpp"

namespace cave {

struct MonitorInfo {
    std::string name;
    PixelRect desktop;  // position and current mode on the desktop
    bool primary = false;
};

}  // namespace cave
