#pragma once
// Generalised perspective projection (Kooima, "Generalized Perspective Projection", 2008):
// the view and asymmetric frustum that make a planar screen a window into the scene for
// an eye anywhere in front of it.
#include "cave/core/math.hpp"

namespace cave {

struct OffAxisView {
    mat4 view;  // world -> eye space aligned with the screen (x right, y up, -z into it)
    mat4 projection;  // right-handed, clip depth 0..1, NDC y up
    float distance;  // eye to the screen plane, metres (negative: eye behind the screen)
};

// pa, pb, pc: the screen's lower-left, lower-right and upper-left corners; pe: the eye.
OffAxisView off_axis_projection(vec3 pa, vec3 pb, vec3 pc, vec3 pe, float near_clip, float far_clip);

}  // namespace cave
