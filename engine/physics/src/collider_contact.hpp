#pragma once
// The contact of a particle with a box or a cylinder collider: the push along `normal` by
// `depth` that puts it `margin` outside, if it is nearer than that. One function for the
// serial reference and the scalar kernel, so both give the same bits (the GPU's shader has
// its copy in shaders/pbd_collide.comp).
#include <algorithm>
#include <cmath>

#include "cave/core/math.hpp"

namespace cave::pbd_detail {

struct Contact {
    vec3 normal{0.0f, 1.0f, 0.0f};
    float depth = 0;  // > 0: push by this much
};

// An axis-aligned box from `lo` to `hi`: outside, the push is away from its nearest point
// (so the edges are rounded by the margin, and a cloth slides over them); inside, out
// through the nearest face.
inline Contact box_contact(vec3 x, vec3 lo, vec3 hi, float margin) {
    Contact c;
    const vec3 q(std::clamp(x.x, lo.x, hi.x), std::clamp(x.y, lo.y, hi.y), std::clamp(x.z, lo.z, hi.z));
    const vec3 d = x - q;
    const float dd = d.x * d.x + d.y * d.y + d.z * d.z;
    if (dd > 0.0f) {
        if (dd >= margin * margin) return c;
        const float len = std::sqrt(dd);
        c.normal = d * (1.0f / len);
        c.depth = margin - len;
        return c;
    }
    // Inside: the face nearest, in the order -x, +x, -y, +y, -z, +z (ties: the first).
    const float faces[6] = {x.x - lo.x, hi.x - x.x, x.y - lo.y, hi.y - x.y, x.z - lo.z, hi.z - x.z};
    int nearest = 0;
    for (int f = 1; f < 6; ++f)
        if (faces[f] < faces[nearest]) nearest = f;
    c.normal = vec3(0.0f);
    c.normal[nearest / 2] = nearest % 2 == 0 ? -1.0f : 1.0f;
    c.depth = faces[nearest] + margin;
    return c;
}

// A solid cylinder with flat caps, its axis from `a` to `b`: a pan on a stove, a post.
// Within its inflated volume the push is out through the nearest of the two caps and the side.
inline Contact cylinder_contact(vec3 x, vec3 a, vec3 b, float radius, float margin) {
    Contact c;
    const vec3 ab = b - a;
    const float length = std::sqrt(ab.x * ab.x + ab.y * ab.y + ab.z * ab.z);
    if (length < 1e-9f) return c;
    const vec3 axis = ab * (1.0f / length);
    const vec3 ax = x - a;
    const float along = ax.x * axis.x + ax.y * axis.y + ax.z * axis.z;
    const vec3 radial = ax - along * axis;
    const float r = std::sqrt(radial.x * radial.x + radial.y * radial.y + radial.z * radial.z);
    if (along <= -margin || along >= length + margin || r >= radius + margin) return c;
    const float top = length + margin - along, bottom = along + margin, side = radius + margin - r;
    if (top <= bottom && top <= side) {
        c.normal = axis;
        c.depth = top;
    } else if (bottom <= side) {
        c.normal = -axis;
        c.depth = bottom;
    } else {
        // On the axis itself any radial direction will do: one perpendicular to it.
        c.normal = r > 1e-9f ? radial * (1.0f / r) : (std::abs(axis.y) < 0.9f ? glm::normalize(glm::cross(axis, vec3(0, 1, 0))) : vec3(1, 0, 0));
        c.depth = side;
    }
    return c;
}

}  // namespace cave::pbd_detail
