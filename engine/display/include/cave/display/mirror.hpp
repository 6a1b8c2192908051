#pragma once
// The mirror stereoscopic display of Marreiros & Smedby (SIGRAD 2014): one monitor and a
// first-surface mirror standing vertically on it. The left eye looks straight at the left
// window of the monitor; the right eye sees the right window in the mirror. The right
// window's image is rendered for the *reflected* right window (the right window mirrored
// through the mirror plane) and flipped horizontally.
//
// Frame (metres): the monitor in the plane z = 0, centred on x = 0, y = 0 its vertical
// centre; the viewer in front at z > 0, y up. Per the paper the left window starts at the
// monitor's left edge, the mirror's front edge stands on the left window's right edge and
// its back edge on the vertical line through the left window's centre; the eyes sit
// around the back edge, `nose_distance` away from it, IPD apart. The right window is the
// rest of the monitor (wider than the left: the reflection skews it).
#include <optional>

#include "cave/core/math.hpp"

namespace cave {

struct MirrorSetup {
    float display_width = 0.531f;  // the monitor's visible width (24-inch 16:9: 0.531 m x 0.299 m)
    float display_height = 0.299f;
    float mirror_width = 0.30f;  // horizontal size of the mirror
    float ipd = 0.065f;
    float nose_distance = 0.08f;  // eyes to the mirror's back edge
    std::optional<float> left_window;  // width of the left window; none: the symmetric optimum
};

struct MirrorGeometry {
    bool valid = false;  // false: the set-up cannot work (see why)
    const char* why = "";
    float left_window = 0;  // width used
    vec3 left_eye{0.0f}, right_eye{0.0f};
    vec3 mirror_front{0.0f}, mirror_back{0.0f};  // the mirror's edges at y = 0
    vec4 plane{0.0f};  // a x + b y + c z + d = 0, (a, b, c) unit, towards the right eye
    mat4 reflection{1.0f};  // the paper's eq. 1
    // Windows on the monitor (z = 0) as corners: lower-left, lower-right, upper-left.
    vec3 left_window_corners[3];
    vec3 right_window_corners[3];
    // The reflected right window as the right eye sees it (corners ordered so that it is
    // an ordinary window for that eye; its image is flipped onto the right window).
    vec3 reflected_right_corners[3];
    float symmetry_error = 0;  // metres between the reflected window's left edge and the right eye's left-most ray
    float window_angle_deg = 0;  // between the left and the reflected right windows
    // The stereo region's horizontal fields of view (top view; the paper's Figs. 3, 6, 7).
    // The region is the intersection of the left eye's frustum through the left window and
    // the right eye's through the reflected right window. In front of the window it is a
    // triangle whose apex is where the left eye's right-most ray crosses the right eye's
    // left-most ray: FoV F is the angle at that apex. Behind the window it opens between
    // the left eye's left-most ray and the right eye's right-most ray: FoV B is the angle
    // between those two rays. Both are computed from the rays themselves, so they mean the
    // same for a non-symmetric set-up.
    float fov_front_deg = 0;
    float fov_behind_deg = 0;
};

// The reflection matrix of a plane a x + b y + c z + d = 0 with (a, b, c) of unit length.
mat4 reflection_matrix(vec4 plane);

MirrorGeometry mirror_geometry(const MirrorSetup& setup);

}  // namespace cave
