#include "cave/render/render_view.hpp"

#include <algorithm>
#include <cmath>

namespace cave {

mat4 vulkan_clip_from_view(const RenderView& v) {
    mat4 flip(1.0f);
    flip[1][1] = -1.0f;  // NDC y up -> Vulkan's y down
    if (v.flip_x) flip[0][0] = -1.0f;
    return flip * v.projection;
}

RenderView view_from_camera_matrix(const mat4& camera_world, const mat4& projection, PixelRect viewport, std::string name) {
    RenderView v;
    v.name = std::move(name);
    v.eye_position = vec3(camera_world[3]);
    v.view = glm::inverse(camera_world);
    v.projection = projection;
    v.viewport = viewport;
    return v;
}

RenderView frame_bounds(const Aabb& bounds, float yfov, float aspect, PixelRect viewport) {
    const vec3 centre = bounds.empty() ? vec3(0.0f) : bounds.centre();
    const float radius = bounds.empty() ? 1.0f : std::max(glm::length(bounds.extent()) * 0.5f, 1e-3f);
    // Distance at which a sphere of `radius` fits both the vertical and horizontal field.
    const float half = std::min(yfov * 0.5f, std::atan(std::tan(yfov * 0.5f) * aspect));
    const float distance = radius / std::sin(half) * 1.05f;
    const vec3 direction = glm::normalize(vec3(0.0f, 0.35f, 1.0f));
    const vec3 eye = centre + direction * distance;
    RenderView v;
    v.name = "auto";
    v.eye_position = eye;
    v.view = glm::lookAtRH(eye, centre, vec3(0, 1, 0));
    v.projection = glm::perspectiveRH_ZO(yfov, aspect, std::max(distance - radius * 1.5f, distance * 0.01f), distance + radius * 2.0f);
    v.viewport = viewport;
    return v;
}

}  // namespace cave
