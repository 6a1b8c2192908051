#include "cave/display/off_axis.hpp"

namespace cave {

OffAxisView off_axis_projection(vec3 pa, vec3 pb, vec3 pc, vec3 pe, float n, float f) {
    // Screen basis: right, up and the normal pointing out of the screen towards the viewer.
    const vec3 vr = glm::normalize(pb - pa);
    const vec3 vu = glm::normalize(pc - pa);
    const vec3 vn = glm::normalize(glm::cross(vr, vu));
    // From the eye to the corners.
    const vec3 va = pa - pe, vb = pb - pe, vc = pc - pe;
    const float d = -glm::dot(va, vn);  // eye to screen plane
    const float scale = n / d;
    const float l = glm::dot(vr, va) * scale;
    const float r = glm::dot(vr, vb) * scale;
    const float b = glm::dot(vu, va) * scale;
    const float t = glm::dot(vu, vc) * scale;

    OffAxisView out;
    out.distance = d;
    out.projection = glm::frustumRH_ZO(l, r, b, t, n, f);
    // Rotate the world into the screen's basis (rows vr, vu, vn), after moving the eye to
    // the origin.
    mat4 rotation(1.0f);
    rotation[0] = vec4(vr.x, vu.x, vn.x, 0.0f);
    rotation[1] = vec4(vr.y, vu.y, vn.y, 0.0f);
    rotation[2] = vec4(vr.z, vu.z, vn.z, 0.0f);
    out.view = rotation * glm::translate(mat4(1.0f), -pe);
    return out;
}

}  // namespace cave
