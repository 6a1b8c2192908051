#include "cave/display/mirror.hpp"

#include <algorithm>
#include <cmath>
#include <optional>

namespace cave {

mat4 reflection_matrix(vec4 p) {
    const float a = p.x, b = p.y, c = p.z, d = p.w;
    // Eq. 1 of the paper, written row by row; GLM stores columns, hence the transpose.
    const mat4 rows(1 - 2 * a * a, -2 * a * b, -2 * a * c, -2 * a * d, -2 * a * b, 1 - 2 * b * b, -2 * b * c, -2 * b * d, -2 * a * c, -2 * b * c,
                    1 - 2 * c * c, -2 * c * d, 0, 0, 0, 1);
    return glm::transpose(rows);
}

namespace {

vec3 reflect_point(const mat4& m, vec3 p) { return vec3(m * vec4(p, 1.0f)); }

// In the top view (x, z): does the segment from p to q cross the segment from a to b?
bool crosses_segment(vec3 p, vec3 q, vec3 a, vec3 b) {
    const vec2 r(q.x - p.x, q.z - p.z), s(b.x - a.x, b.z - a.z), w(a.x - p.x, a.z - p.z);
    const float den = r.x * s.y - r.y * s.x;
    if (std::abs(den) < 1e-12f) return false;
    const float t = (w.x * s.y - w.y * s.x) / den;  // along p -> q
    const float u = (w.x * r.y - w.y * r.x) / den;  // along a -> b
    const float eps = 1e-5f;
    return t > 0.0f && t <= 1.0f + eps && u >= -eps && u <= 1.0f + eps;
}

MirrorGeometry build(const MirrorSetup& s, float left_window) {
    MirrorGeometry g;
    g.left_window = left_window;
    const float half_h = s.display_height * 0.5f;
    const float x_l = -s.display_width * 0.5f;
    const float x_r = x_l + left_window;
    const float x_c = x_l + left_window * 0.5f;
    const float run = left_window * 0.5f;
    if (s.mirror_width <= run) {
        g.why = "the mirror is narrower than half the left window";
        return g;
    }
    const float z_b = std::sqrt(s.mirror_width * s.mirror_width - run * run);
    g.mirror_front = vec3(x_r, 0, 0);
    g.mirror_back = vec3(x_c, 0, z_b);
    g.left_eye = vec3(x_c - s.ipd * 0.5f, 0, z_b + s.nose_distance);
    g.right_eye = vec3(x_c + s.ipd * 0.5f, 0, z_b + s.nose_distance);

    // The mirror plane (vertical, through both edges), its normal towards the right eye.
    vec3 n = glm::normalize(glm::cross(g.mirror_back - g.mirror_front, vec3(0, 1, 0)));
    if (glm::dot(n, g.right_eye - g.mirror_front) < 0) n = -n;
    g.plane = vec4(n, -glm::dot(n, g.mirror_front));
    g.reflection = reflection_matrix(g.plane);

    // The paper's two validity rules. Second rule first, as we read it: the left eye's rays
    // into the left window must not meet the mirror. The left window lies on the mirror's
    // back side, so that holds exactly when the left eye is on the back side too (the mirror
    // plane passes between the eyes); an eye on the reflecting side would look at the
    // mirror's face, its right-most ray (to the front edge) the first one blocked. Small
    // mirrors fail it: the eyes come close to the monitor and the plane tilts past the left eye.
    if (glm::dot(n, g.left_eye) + g.plane.w >= 0) {
        g.why = "the mirror blocks the left eye's view of the left window (the mirror plane does not pass between the eyes)";
        return g;
    }
    // The first rule: the right window is the rest of the monitor, right of the mirror's front
    // edge, and the right eye's left-most ray -- to the reflection of the window's far edge --
    // must meet the mirror, so the right eye sees the whole window in it.
    const float x_far = s.display_width * 0.5f;
    if (x_far <= x_r) {
        g.why = "the left window leaves no room for the right window";
        return g;
    }
    const vec3 far_reflected = reflect_point(g.reflection, vec3(x_far, 0, 0));
    if (!crosses_segment(g.right_eye, far_reflected, g.mirror_front, g.mirror_back)) {
        g.why = "the right eye's left-most ray misses the mirror (mirror too small for this window)";
        return g;
    }
    g.left_window_corners[0] = vec3(x_l, -half_h, 0);
    g.left_window_corners[1] = vec3(x_r, -half_h, 0);
    g.left_window_corners[2] = vec3(x_l, half_h, 0);
    g.right_window_corners[0] = vec3(x_r, -half_h, 0);
    g.right_window_corners[1] = vec3(x_far, -half_h, 0);
    g.right_window_corners[2] = vec3(x_r, half_h, 0);
    // Reflected, left and right swap: the reflection of the far (right) edge is the left
    // edge of the window the right eye looks through.
    g.reflected_right_corners[0] = reflect_point(g.reflection, g.right_window_corners[1]);
    g.reflected_right_corners[1] = reflect_point(g.reflection, g.right_window_corners[0]);
    g.reflected_right_corners[2] = reflect_point(g.reflection, vec3(x_far, half_h, 0));

    // Symmetry (the paper's criterion): the right eye's left-most ray, through the left
    // window's left edge, should pass through the reflected window's left edge.
    const vec3 a = g.right_eye, b = vec3(x_l, 0, 0), p = vec3(g.reflected_right_corners[0].x, 0, g.reflected_right_corners[0].z);
    const vec3 dir = glm::normalize(b - a);
    g.symmetry_error = glm::length((p - a) - dir * glm::dot(p - a, dir));
    const vec3 reflected_right_axis = glm::normalize(g.reflected_right_corners[1] - g.reflected_right_corners[0]);
    g.window_angle_deg = glm::degrees(std::acos(std::clamp(glm::dot(reflected_right_axis, vec3(1, 0, 0)), -1.0f, 1.0f)));

    // The frusta's bounding rays in the top view (see fov_front_deg).
    const auto top = [](vec3 v) { return glm::normalize(vec2(v.x, v.z)); };
    const auto angle_deg = [](vec2 u, vec2 v) { return glm::degrees(std::acos(std::clamp(glm::dot(u, v), -1.0f, 1.0f))); };
    const vec3 left_edge(x_l, 0, 0), right_edge(x_r, 0, 0);
    const vec2 left_eye_leftmost = top(left_edge - g.left_eye), left_eye_rightmost = top(right_edge - g.left_eye);
    const vec2 right_eye_leftmost = top(g.reflected_right_corners[0] - g.right_eye);
    const vec2 right_eye_rightmost = top(g.reflected_right_corners[1] - g.right_eye);
    g.fov_front_deg = angle_deg(left_eye_rightmost, right_eye_leftmost);
    g.fov_behind_deg = angle_deg(left_eye_leftmost, right_eye_rightmost);
    g.valid = true;
    return g;
}

}  // namespace

MirrorGeometry mirror_geometry(const MirrorSetup& s) {
    if (s.left_window) return build(s, *s.left_window);
    // The left window size that makes the stereo region symmetric: a scan over (0, W/2),
    // then golden-section refinement around the best valid sample.
    const float hi = s.display_width * 0.5f;
    float best = -1, best_error = 1e30f;
    const int samples = 400;
    // When no size works, the reason most sizes fail is the one to report. The reasons are
    // string literals, so their addresses identify them.
    const char* reasons[4] = {};
    int reason_counts[4] = {};
    float reason_window[4] = {};
    for (int i = 1; i < samples; ++i) {
        const float l = hi * static_cast<float>(i) / samples;
        const MirrorGeometry g = build(s, l);
        if (g.valid && g.symmetry_error < best_error) {
            best = l;
            best_error = g.symmetry_error;
        }
        if (!g.valid) {
            for (int r = 0; r < 4; ++r) {
                if (reasons[r] == nullptr) reasons[r] = g.why, reason_window[r] = l;
                if (reasons[r] == g.why) {
                    ++reason_counts[r];
                    break;
                }
            }
        }
    }
    if (best < 0) {
        const int common = static_cast<int>(std::max_element(reason_counts, reason_counts + 4) - reason_counts);
        MirrorGeometry g = build(s, reason_window[common]);
        g.valid = false;
        if (!*g.why) g.why = "no left window size gives a working set-up";
        return g;
    }
    float a = std::max(best - hi / samples, 1e-4f), b = std::min(best + hi / samples, hi);
    const float phi = 0.6180339887f;
    for (int i = 0; i < 60; ++i) {
        const float c = b - phi * (b - a), d = a + phi * (b - a);
        const MirrorGeometry gc = build(s, c), gd = build(s, d);
        const float ec = gc.valid ? gc.symmetry_error : 1e30f, ed = gd.valid ? gd.symmetry_error : 1e30f;
        if (ec < ed) b = d;
        else a = c;
    }
    return build(s, 0.5f * (a + b));
}

}  // namespace cave
