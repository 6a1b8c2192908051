#pragma once
// Per-view culling: which instances of a batch a view can see. Conservative: an instance
// is dropped only when its bounding sphere lies wholly outside one of the view's frustum
// planes, so culling never changes an image. The CAVE's walls each see a part of the
// scene, and a CPU rasteriser pays vertex work for every instance it is handed.
#include <array>
#include <span>

#include "cave/core/math.hpp"

namespace cave {

struct BoundingSphere {
    vec3 centre{0.0f};
    float radius = -1.0f;  // negative: no bounds (never culled)
    bool valid() const { return radius >= 0.0f; }
};

// The sphere about the centre of the points' box that holds them all (not the smallest,
// conservative either way); invalid for no points.
BoundingSphere bounding_sphere(std::span<const vec3> points);

// A sphere in local space through an instance's model matrix (radius by its largest axis
// scale, so the result contains the transformed sphere under any affine transform).
BoundingSphere transformed(const BoundingSphere& local, const mat4& model);

// The side and near planes of a Vulkan clip-space frustum (-w <= x, y <= w, 0 <= z),
// normalised, inside where dot(xyz, p) + w >= 0. The far plane is left out: a far plane
// at infinity has none, and keeping distant geometry is always safe.
struct Frustum {
    std::array<vec4, 5> planes{};
};
Frustum frustum_from_clip(const mat4& clip_from_world);

bool outside(const Frustum& frustum, const BoundingSphere& sphere);

}  // namespace cave
