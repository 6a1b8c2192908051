#include <iostream>

#include "cave/display/rig.hpp"
#include "cave/options/args.hpp"
#include "cave/options/render_options.hpp"
#include "commands.hpp"

namespace cave {

namespace {
constexpr const char* views_usage = R"(usage: cave views --display FILE [--head X,Y,Z] [--yaw DEG] [--mode paper|tracked] [--json]

Prints the views a display rig makes for a head pose: per screen and eye the eye position,
view and projection matrices (column-major, as GLM stores them), the viewport in output
pixels from the top-left, and whether the image is mirrored.

options:
  --display FILE   a display configuration (content/displays/*.json)
  --head X,Y,Z     head position in the rig's frame, metres (default: the display's)
  --yaw DEG        head yaw about y, degrees (default 0; stereo eyes follow it)
  --mode M         tracked (default: off-axis per screen) or paper (the paper's fixed cameras)
  --json           JSON output
  -h, --help       this text
)";

Json matrix(const mat4& m) {
    Json a = Json::array();
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r) a.push_back(m[c][r]);
    return a;
}
}  // namespace

int cmd_views(const std::vector<std::string>& argv) {
    const cli::Args args(argv, {{"display", "head", "yaw", "mode"}, {"help", "json"}, 0});
    if (args.flag("help")) {
        std::cout << views_usage;
        return 0;
    }
    const auto file = args.value("display");
    if (!file) throw cli::UsageError("--display FILE is required");
    const DisplayConfig display = load_display_config(*file);
    const HeadPose head = head_pose(args, display);
    const auto views = rig_views(display, head, rig_mode(args));
    Json out;
    out["convention"] = view_convention;
    out["display"] = display.name;
    out["output"] = {{"width", display.width}, {"height", display.height}, {"refresh_hz", display.refresh_hz}};
    out["views"] = Json::array();
    for (const DisplayView& v : views) {
        out["views"].push_back({{"name", v.name},
                                {"eye", to_string(v.eye)},
                                {"eye_position", {v.eye_position.x, v.eye_position.y, v.eye_position.z}},
                                {"view", matrix(v.view)},
                                {"projection", matrix(v.projection)},
                                {"viewport", {v.viewport.x, v.viewport.y, v.viewport.width, v.viewport.height}},
                                {"flip_x", v.flip_x},
                                {"image", v.image}});
    }
    if (args.flag("json")) {
        std::cout << out.dump(2) << "\n";
        return 0;
    }
    std::cout << display.name << ": " << display.width << "x" << display.height << " at " << display.refresh_hz << " Hz, head (" << head.position.x
              << ", " << head.position.y << ", " << head.position.z << ")\n";
    for (const DisplayView& v : views) {
        std::cout << "  " << v.name << " [" << to_string(v.eye) << "] viewport " << v.viewport.x << "," << v.viewport.y << " " << v.viewport.width
                  << "x" << v.viewport.height << (v.flip_x ? " mirrored" : "") << "\n";
    }
    return 0;
}

}  // namespace cave
