#pragma once
// Display rigs as pure math: a head pose in, a list of views out (eye, view matrix,
// projection, viewport in the output image, horizontal flip, eye tag, output image).
// The renderer draws them; the rig knows nothing about Vulkan.
//
// Conventions of every view: view matrices map the rig frame (right-handed, y up,
// metres) to a right-handed eye space looking down -z; projections give clip depth 0..1
// with NDC y UP; viewports are pixels from the top-left of the output image.
#include <string>
#include <vector>

#include "cave/core/view.hpp"
#include "cave/display/display_config.hpp"

namespace cave {

enum class RigMode {
    tracked,  // off-axis projection per screen and eye from the head pose (Kooima)
    paper,  // the paper's fixed cameras: 90 degrees, turned by each screen's paper_yaw_deg
};

struct HeadPose {
    vec3 position{0.0f, 1.7f, 0.0f};
    quat orientation{1.0f, 0.0f, 0.0f, 0.0f};  // the head's right axis is orientation * +x
};

// Rigs make the views the renderer draws (cave/core/view.hpp).
using DisplayView = RenderView;

// The one sentence `cave views --json` prints as "convention".
extern const char* const view_convention;

// Eye positions for a head: mono -> the head centre; stereo -> +-ipd/2 along its right axis.
vec3 eye_position(const HeadPose& head, Eye eye, float ipd);

std::vector<DisplayView> rig_views(const DisplayConfig& display, const HeadPose& head, RigMode mode);
// The same into `out` (cleared first), reusing its storage: for a head that moves every frame.
void rig_views(const DisplayConfig& display, const HeadPose& head, RigMode mode, std::vector<DisplayView>& out);

// The views that draw output image `image` (0, or 1 for a stereo output's right eye:
// StereoOutput::two_images, anaglyph and column-interleaved draw two images per frame).
std::vector<DisplayView> views_of_image(const std::vector<DisplayView>& views, std::uint32_t image);
void views_of_image(const std::vector<DisplayView>& views, std::uint32_t image, std::vector<DisplayView>& out);  // reuses out

// Where on `screen` the ray from `eye` through `point` hits, as a pixel of the output image
// (x from the left, y from the top, continuous), or nothing if it misses the screen's plane
// in front of the eye. For tests and calibration.
std::optional<vec2> ray_hit_pixel(const Screen& screen, vec3 eye, vec3 point);

// Where a view draws `point`: its pixel in the output image (continuous), or nothing if
// behind the eye.
std::optional<vec2> project_to_pixel(const DisplayView& view, vec3 point);

}  // namespace cave
