#include "cave/display/rig.hpp"

#include <cmath>

#include "cave/display/off_axis.hpp"

namespace cave {

const char* const view_convention =
    "view: rig frame (right-handed, y up, metres) to eye space looking down -z; projection: clip depth 0..1, "
    "NDC y up (the renderer flips y for Vulkan, whose NDC y points down the image); matrices column-major as GLM "
    "stores them; viewport: [x, y, width, height] in output pixels from the top-left; flip_x: mirror the image "
    "horizontally (done in the projection with front faces swapped)";

vec3 eye_position(const HeadPose& head, Eye eye, float ipd) {
    if (eye == Eye::mono) return head.position;
    const vec3 right = glm::normalize(head.orientation * vec3(1, 0, 0));
    return head.position + right * (eye == Eye::left ? -0.5f * ipd : 0.5f * ipd);
}

namespace {

// The monitor fills the output: metres on the monitor plane -> output pixels.
PixelRect window_pixels(const DisplayConfig& d, const vec3 corners[3]) {
    const MirrorSetup& m = *d.mirror;
    auto px = [&](float x) { return (x + m.display_width * 0.5f) / m.display_width * static_cast<float>(d.width); };
    auto py = [&](float y) { return (m.display_height * 0.5f - y) / m.display_height * static_cast<float>(d.height); };
    const auto x0 = static_cast<std::int32_t>(std::lround(px(corners[0].x)));
    const auto x1 = static_cast<std::int32_t>(std::lround(px(corners[1].x)));
    const auto y0 = static_cast<std::int32_t>(std::lround(py(corners[2].y)));
    const auto y1 = static_cast<std::int32_t>(std::lround(py(corners[0].y)));
    return {x0, y0, static_cast<std::uint32_t>(x1 - x0), static_cast<std::uint32_t>(y1 - y0)};
}

std::vector<DisplayView> mirror_views(const DisplayConfig& d) {
    const MirrorGeometry g = mirror_geometry(*d.mirror);
    std::vector<DisplayView> out;
    DisplayView left;
    left.name = "left window";
    left.eye = Eye::left;
    left.eye_position = g.left_eye;
    const OffAxisView l =
        off_axis_projection(g.left_window_corners[0], g.left_window_corners[1], g.left_window_corners[2], g.left_eye, d.near_clip, d.far_clip);
    left.view = l.view;
    left.projection = l.projection;
    left.viewport = window_pixels(d, g.left_window_corners);
    out.push_back(left);
    // The right eye looks through the reflected right window; its image lands on the right
    // window mirrored, so the view is flipped horizontally.
    DisplayView right;
    right.name = "right window";
    right.eye = Eye::right;
    right.eye_position = g.right_eye;
    const OffAxisView r = off_axis_projection(g.reflected_right_corners[0], g.reflected_right_corners[1], g.reflected_right_corners[2], g.right_eye,
                                              d.near_clip, d.far_clip);
    right.view = r.view;
    right.projection = r.projection;
    right.viewport = window_pixels(d, g.right_window_corners);
    right.flip_x = true;
    out.push_back(right);
    return out;
}

}  // namespace

std::vector<DisplayView> rig_views(const DisplayConfig& display, const HeadPose& head, RigMode mode) {
    std::vector<DisplayView> out;
    rig_views(display, head, mode, out);
    return out;
}

void rig_views(const DisplayConfig& display, const HeadPose& head, RigMode mode, std::vector<DisplayView>& out) {
    out.clear();
    if (display.mirror) {  // the head is fixed by the set-up
        out = mirror_views(display);
        return;
    }
    const bool stereo = display.stereo != StereoMode::mono && display.stereo != StereoMode::mirror;
    const Eye eyes[2] = {stereo ? Eye::left : Eye::mono, Eye::right};
    const std::size_t eye_count = stereo ? 2 : 1;
    const bool packed = display.stereo == StereoMode::side_by_side || display.stereo == StereoMode::top_bottom;
    for (std::size_t e = 0; e < eye_count; ++e) {
        const vec3 eye = eye_position(head, eyes[e], display.ipd);
        for (const Screen& screen : display.screens) {
            DisplayView v;
            v.name = screen.name;
            v.eye = eyes[e];
            v.eye_position = eye;
            v.viewport = screen.viewport;
            v.image = packed ? 0u : static_cast<std::uint32_t>(e);
            if (packed) {
                // Each eye gets half of the screen's viewport; the projector stretches it back.
                PixelRect& r = v.viewport;
                if (display.stereo == StereoMode::side_by_side) {
                    const std::uint32_t half = r.width / 2;
                    if (e == 1) r.x += static_cast<std::int32_t>(half);
                    r.width = e == 1 ? r.width - half : half;
                } else {
                    const std::uint32_t half = r.height / 2;
                    if (e == 1) r.y += static_cast<std::int32_t>(half);
                    r.height = e == 1 ? r.height - half : half;
                }
            }
            if (mode == RigMode::paper && screen.paper_yaw_deg) {
                // Unity's set-up: a camera at the eye turned by the screen's yaw, 90 degrees,
                // symmetric, aspect of the viewport.
                const float aspect = static_cast<float>(screen.viewport.width) / static_cast<float>(screen.viewport.height);
                const mat4 camera =
                    glm::translate(mat4(1.0f), eye) * glm::mat4_cast(glm::angleAxis(glm::radians(*screen.paper_yaw_deg), vec3(0, 1, 0)));
                v.view = glm::inverse(camera);
                v.projection = glm::perspectiveRH_ZO(glm::radians(90.0f), aspect, display.near_clip, display.far_clip);
            } else {
                const OffAxisView o =
                    off_axis_projection(screen.lower_left, screen.lower_right, screen.upper_left, eye, display.near_clip, display.far_clip);
                v.view = o.view;
                v.projection = o.projection;
            }
            out.push_back(v);
        }
    }
}

std::vector<DisplayView> views_of_image(const std::vector<DisplayView>& views, std::uint32_t image) {
    std::vector<DisplayView> out;
    views_of_image(views, image, out);
    return out;
}

void views_of_image(const std::vector<DisplayView>& views, std::uint32_t image, std::vector<DisplayView>& out) {
    out.clear();
    for (const DisplayView& v : views)
        if (v.image == image) out.push_back(v);
}

std::optional<vec2> ray_hit_pixel(const Screen& s, vec3 eye, vec3 point) {
    const vec3 right = s.lower_right - s.lower_left, up = s.upper_left - s.lower_left;
    const vec3 normal = glm::normalize(glm::cross(right, up));
    const vec3 dir = point - eye;
    const float denom = glm::dot(dir, normal);
    if (std::abs(denom) < 1e-9f) return std::nullopt;
    const float t = glm::dot(s.lower_left - eye, normal) / denom;
    if (t <= 0.0f) return std::nullopt;
    const vec3 hit = eye + dir * t;
    const float u = glm::dot(hit - s.lower_left, right) / glm::dot(right, right);  // 0 left .. 1 right
    const float w = glm::dot(hit - s.lower_left, up) / glm::dot(up, up);  // 0 bottom .. 1 top
    return vec2(static_cast<float>(s.viewport.x) + u * static_cast<float>(s.viewport.width),
                static_cast<float>(s.viewport.y) + (1.0f - w) * static_cast<float>(s.viewport.height));
}

std::optional<vec2> project_to_pixel(const DisplayView& v, vec3 point) {
    const vec4 clip = v.projection * v.view * vec4(point, 1.0f);
    if (clip.w <= 0.0f) return std::nullopt;
    float x = clip.x / clip.w;
    if (v.flip_x) x = -x;
    const float y = clip.y / clip.w;
    return vec2(static_cast<float>(v.viewport.x) + (x * 0.5f + 0.5f) * static_cast<float>(v.viewport.width),
                static_cast<float>(v.viewport.y) + (0.5f - y * 0.5f) * static_cast<float>(v.viewport.height));
}

}  // namespace cave
