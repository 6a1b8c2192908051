#pragma once
// A virtual projection rig for camera-based calibration (cave calibrate-projector --simulate):
// a curved screen -- a segment of a vertical cylinder, seen from inside -- lit by projectors
// (pinholes at their poses, each showing an image), photographed by a camera (a pinhole) at
// the sweet spot. Rays are cast per camera pixel: where it meets the screen, each projector
// that lights that point adds its image's light there (linear light, the screen white).
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "cave/core/image_rgba8.hpp"
#include "cave/core/math.hpp"

namespace cave {

struct Pinhole {
    vec3 position{0.0f};
    mat3 world_to_camera{1.0f};  // rows: right, down, forward
    float focal = 500.0f;  // pixels
    std::uint32_t width = 640, height = 360;
    // The pixel (x right, y down, centres at +0.5) a point projects to; none behind.
    std::optional<vec2> project(vec3 point) const;
    vec3 ray(vec2 pixel) const;  // world direction through a pixel
};
// A pinhole at `position` looking at `target`, with a horizontal field of view.
Pinhole look_at(vec3 position, vec3 target, float horizontal_fov_deg, std::uint32_t width, std::uint32_t height);

struct CylinderScreen {
    float radius = 2.5f;  // about the vertical axis through the origin
    float half_angle_deg = 55.0f;  // either side of straight ahead (-z)
    float bottom = 0.3f, top = 2.3f;  // m
    // Where a ray from inside meets the screen, if it does.
    std::optional<vec3> hit(vec3 origin, vec3 direction) const;
};

struct ProjectorRig {
    CylinderScreen screen;
    Pinhole camera;
    std::vector<Pinhole> projectors;
};
// One projector, or two side by side overlapping in the middle, behind the sweet spot.
ProjectorRig simulated_rig(std::size_t projectors);

// The camera's photograph of the screen with each projector showing its image (one per
// projector; an empty image: that projector dark), a little ambient light on the screen.
ImageRgba8 photograph(const ProjectorRig& rig, std::span<const ImageRgba8> images);

}  // namespace cave
