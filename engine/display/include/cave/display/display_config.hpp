#pragma once
// Display configurations (content/displays/*.json): the output image, the stereo mode and
// the physical screens, in metres in the rig's frame (right-handed, y up).
//
//   {"output": {"width": 3072, "height": 768, "refresh_hz": 120},
//    "stereo": {"mode": "mono", "ipd": 0.065},
//    "head": {"default_position": [0, 1.25, 0]},
//    "clip": {"near": 0.05, "far": 500},
//    "screens": [{"name": "centre", "lower_left": [x, y, z], "lower_right": [...],
//                 "upper_left": [...], "viewport": [x, y, w, h], "paper_yaw_deg": 0,
//                 "node": 1}]}
//
// Viewports are output pixels from the top-left. Any number of screens at any angle.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "cave/core/config.hpp"
#include "cave/core/math.hpp"
#include "cave/core/view.hpp"
#include "cave/display/mirror.hpp"

namespace cave {

// mono: one eye at the head centre. pairs: one output image per eye (active shutter
// systems). side_by_side / top_bottom: both eyes packed into each screen's viewport, left
// eye in the left / top half (3D projectors). anaglyph: red from the left eye, green and
// blue from the right. column_interleaved: even output columns left eye, odd right
// (line-interleaved 3D monitors). Quad-buffered stereo is not portable in Vulkan.
// mirror: the single-monitor mirror stereo display (see mirror.hpp); both eyes in one image.
// quad_buffer: frame-sequential stereo for shutter glasses through a swapchain of two image
// layers, where the driver offers it (NVIDIA workstation cards); elsewhere a window shows mono,
// saying why. Headless, it writes the two eyes as `pairs` does.
enum class StereoMode { mono, pairs, side_by_side, top_bottom, anaglyph, column_interleaved, mirror, quad_buffer };
const char* to_string(StereoMode mode);
std::optional<StereoMode> parse_stereo_mode(std::string_view name);

// How the rig's views become output: one image, two images, or two images combined.
enum class StereoOutput { single, two_images, anaglyph, column_interleaved };
StereoOutput stereo_output(StereoMode mode);

// The monitor a screen goes to: by the windowing system's name for it ("DP-1") or by its
// place in the windowing system's list of monitors (0: the first).
struct MonitorRef {
    std::string name;  // empty: by index
    std::uint32_t index = 0;
    std::string text() const;  // "\"DP-1\"" or "#1"
};

// Where a screen's projector correction (warp and blend, engine/warp) is: a JSON grid, or
// a region of an MPCDI export. Paths as given, resolved against the display file's folder.
struct CorrectionRef {
    std::filesystem::path file;  // the JSON grid, or the MPCDI folder / mpcdi.xml
    std::string mpcdi_region;  // empty: a JSON grid
    std::string field;  // where the display names it ("/screens/0/correction"), for messages
};

struct Screen {
    std::string name;
    vec3 lower_left{0.0f};
    vec3 lower_right{0.0f};
    vec3 upper_left{0.0f};
    PixelRect viewport;
    // The paper's untracked layout: this screen's camera turned by this yaw about y
    // (degrees, counter-clockwise seen from above: +90 looks left) with a 90 degree field
    // of view. Only meaningful for square walls around the default head.
    std::optional<float> paper_yaw_deg;
    // The render cluster's node that draws this screen ("node": k, MPI rank k; 0 is the
    // master); none: assigned round-robin (docs/cluster.md).
    std::optional<std::uint32_t> node;
    // The projector output this screen is shown on (`cave run --window --fullscreen`, the
    // cluster's --wall-windows); none: the session's single window.
    std::optional<MonitorRef> monitor;
    // The projector's geometry correction and edge blend, applied after the wall is drawn.
    std::optional<CorrectionRef> correction;

    vec3 upper_right() const { return lower_right + (upper_left - lower_left); }
    vec3 centre() const { return (lower_right + upper_left) * 0.5f; }
};

struct DisplayConfig {
    std::string name;
    std::uint32_t width = 0, height = 0;
    double refresh_hz = 60.0;
    StereoMode stereo = StereoMode::mono;
    float ipd = 0.065f;
    vec3 default_head{0.0f, 1.7f, 0.0f};
    float near_clip = 0.05f;
    float far_clip = 500.0f;
    // The speaker set the rig's room has ("audio": {"speakers": "5.1"}): "stereo" or "5.1".
    std::string speakers = "stereo";
    std::vector<Screen> screens;  // for a mirror rig: none (the windows are computed)
    std::optional<MirrorSetup> mirror;

    // The same rig drawn into an output `factor` times the size (viewports scaled and
    // rounded): small images for tests and previews.
    DisplayConfig scaled(double factor) const;
};

// Throws ConfigError naming the file and field.
DisplayConfig load_display_config(const std::filesystem::path& path);
DisplayConfig parse_display_config(const JsonDocument& doc);

}  // namespace cave
