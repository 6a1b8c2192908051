#include "cave/scene/components.hpp"

namespace cave {

mat4 Camera::projection_matrix(float viewport_aspect) const {
    const float a = aspect > 0.0f ? aspect : viewport_aspect;
    if (projection == Projection::orthographic) {
        return glm::orthoRH_ZO(-xmag, xmag, -ymag, ymag, znear, zfar);
    }
    if (zfar <= 0.0f) return glm::infinitePerspectiveRH(yfov, a, znear);
    return glm::perspectiveRH_ZO(yfov, a, znear, zfar);
}

}  // namespace cave
