// The mirror stereo display (Marreiros & Smedby): reflection matrix, reflected window,
// and the end-to-end check that a point is drawn where the right eye sees it in the mirror.
#include <gtest/gtest.h>

#include "cave/core/rng.hpp"
#include "cave/display/mirror.hpp"
#include "cave/display/rig.hpp"
#include "test_paths.hpp"

namespace cave {

TEST(Mirror, ReflectionMatrixIsAnInvolutionWithDeterminantMinusOne) {
    const vec3 n = glm::normalize(vec3(0.3f, -0.2f, 0.9f));
    const vec4 plane(n, -0.7f);
    const mat4 m = reflection_matrix(plane);
    const mat4 mm = m * m;
    for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j) EXPECT_NEAR(mm[i][j], i == j ? 1.0f : 0.0f, 1e-6f);
    EXPECT_NEAR(glm::determinant(m), -1.0f, 1e-6f);
    // Points on the plane stay; a point off it lands at the same distance on the other side.
    const vec3 on = n * 0.7f + glm::normalize(glm::cross(n, vec3(0, 1, 0))) * 2.0f;
    const vec3 fixed = vec3(m * vec4(on, 1.0f));
    EXPECT_NEAR(glm::length(fixed - on), 0.0f, 1e-5f);
    const vec3 off = on + n * 0.25f;
    EXPECT_NEAR(glm::length(vec3(m * vec4(off, 1.0f)) - (on - n * 0.25f)), 0.0f, 1e-5f);
}

// The default set-up with a 0.20 m left window, worked by hand in the top view: the left
// window spans x = -0.2655..-0.0655, the mirror runs from its right edge (-0.0655, 0) to
// (-0.1655, sqrt(0.3^2 - 0.1^2)) = (-0.1655, 0.282843); the right window is the rest of
// the monitor, -0.0655..0.2655; a corner reflects as p' = p - 2 ((p - front) . n) n with n
// the mirror's unit normal: the far edge (0.2655, 0) lands at (-0.32294, -0.20805).
TEST(Mirror, ReflectedWindowCornersAsComputedByHand) {
    MirrorSetup s;
    s.left_window = 0.20f;
    const MirrorGeometry g = mirror_geometry(s);
    ASSERT_TRUE(g.valid) << g.why;
    EXPECT_NEAR(g.mirror_front.x, -0.0655f, 1e-6f);
    EXPECT_NEAR(g.mirror_back.x, -0.1655f, 1e-6f);
    EXPECT_NEAR(g.mirror_back.z, 0.282843f, 1e-6f);
    EXPECT_NEAR(g.right_eye.x, -0.1655f + 0.0325f, 1e-6f);
    EXPECT_NEAR(g.right_eye.z, 0.362843f, 1e-6f);
    // By hand: the mirror's direction (-0.1, 0.282843) / 0.3; the normal towards the right eye.
    const vec2 dir = vec2(-0.1f, 0.282843f) / 0.3f;
    vec2 n(dir.y, -dir.x);
    if (glm::dot(n, vec2(g.right_eye.x, g.right_eye.z) - vec2(-0.0655f, 0.0f)) < 0) n = -n;
    auto reflect = [&](vec2 p) { return p - 2.0f * glm::dot(p - vec2(-0.0655f, 0.0f), n) * n; };
    // The right window's near edge is the mirror's front edge: it reflects onto itself.
    EXPECT_NEAR(g.reflected_right_corners[1].x, -0.0655f, 1e-5f);
    EXPECT_NEAR(g.reflected_right_corners[1].z, 0.0f, 1e-5f);
    EXPECT_NEAR(g.right_window_corners[1].x, 0.2655f, 1e-6f);
    const vec2 expected = reflect(vec2(0.2655f, 0.0f));
    EXPECT_NEAR(expected.x, -0.32294f, 1e-4f);  // the worked numbers above
    EXPECT_NEAR(expected.y, -0.20805f, 1e-4f);
    EXPECT_NEAR(g.reflected_right_corners[0].x, expected.x, 1e-5f);
    EXPECT_NEAR(g.reflected_right_corners[0].z, expected.y, 1e-5f);
    // And heights are untouched by a vertical mirror.
    EXPECT_NEAR(g.reflected_right_corners[2].y, 0.1495f, 1e-6f);
}

TEST(Mirror, TheOptimumMakesTheStereoRegionSymmetric) {
    const MirrorGeometry g = mirror_geometry(MirrorSetup{});
    ASSERT_TRUE(g.valid) << g.why;
    EXPECT_GT(g.left_window, 0.0f);
    EXPECT_LT(g.left_window, 0.531f / 2);
    EXPECT_LT(g.symmetry_error, 1e-4f);  // a symmetric stereo region exists for this set-up
    EXPECT_NEAR(g.left_window, 0.194f, 0.002f);  // by the same construction in a few lines of Python
    MirrorSetup off;
    off.left_window = g.left_window * 1.1f;
    const MirrorGeometry wider = mirror_geometry(off);
    ASSERT_TRUE(wider.valid);
    EXPECT_GT(wider.symmetry_error, 0.01f);
    // Too small a left window for this mirror: the right eye's left-most ray misses it.
    off.left_window = g.left_window * 0.7f;
    const MirrorGeometry narrow = mirror_geometry(off);
    EXPECT_FALSE(narrow.valid);
    EXPECT_NE(std::string(narrow.why).find("misses the mirror"), std::string::npos);
}

// Trace a ray from the right eye towards a point, reflect it off the mirror, follow it to
// the monitor: the rendered (flipped) right image shows the point at that pixel.
TEST(Mirror, RightEyeRaysThroughTheMirrorLandWhereThePointIsDrawn) {
    const DisplayConfig d = load_display_config(test::content("displays/mirror-24in.json"));
    ASSERT_TRUE(d.mirror);
    const MirrorGeometry g = mirror_geometry(*d.mirror);
    const auto views = rig_views(d, HeadPose{}, RigMode::tracked);
    ASSERT_EQ(views.size(), 2u);
    const DisplayView& left = views[0];
    const DisplayView& right = views[1];
    EXPECT_TRUE(right.flip_x);
    EXPECT_FALSE(left.flip_x);
    EXPECT_EQ(left.viewport.x, 0);
    EXPECT_EQ(right.viewport.x, static_cast<std::int32_t>(left.viewport.width));
    const vec3 n(g.plane);
    Pcg32 rng = Pcg32::from_seed(12);
    int checked = 0;
    for (int i = 0; i < 5000 && checked < 1000; ++i) {
        // Candidates around the monitor, in front of and behind it.
        const vec3 p(static_cast<float>(rng.uniform(-0.6, 0.6)), static_cast<float>(rng.uniform(-0.3, 0.3)),
                     static_cast<float>(rng.uniform(-0.6, 0.2)));
        // In the stereo region: seen by both eyes through their windows.
        const auto lp = project_to_pixel(left, p);
        const auto rp = project_to_pixel(right, p);
        auto inside = [](const std::optional<vec2>& px, const PixelRect& r) {
            return px && px->x > static_cast<float>(r.x) && px->x < static_cast<float>(r.x) + static_cast<float>(r.width) && px->y > 0.0f &&
                   px->y < static_cast<float>(r.height);
        };
        if (!inside(lp, left.viewport) || !inside(rp, right.viewport)) continue;
        // The physical path: right eye -> mirror -> monitor.
        const vec3 e = g.right_eye;
        const vec3 dir = glm::normalize(p - e);
        const float t = -(glm::dot(n, e) + g.plane.w) / glm::dot(n, dir);
        ASSERT_GT(t, 0.0f);
        const vec3 s = e + dir * t;
        const vec3 bounced = dir - 2.0f * glm::dot(dir, n) * n;
        const float u = -s.z / bounced.z;
        ASSERT_GT(u, 0.0f);
        const vec3 q = s + bounced * u;  // on the monitor
        const float qx = (q.x + d.mirror->display_width * 0.5f) / d.mirror->display_width * static_cast<float>(d.width);
        const float qy = (d.mirror->display_height * 0.5f - q.y) / d.mirror->display_height * static_cast<float>(d.height);
        ASSERT_NEAR(rp->x, qx, 0.5f) << "point " << i;
        ASSERT_NEAR(rp->y, qy, 0.5f) << "point " << i;
        ++checked;
    }
    EXPECT_GT(checked, 200);
}

// At the symmetric optimum the stereo region is symmetric about the left window's centre,
// and its fields of view follow from the eye distance alone: FoV F = 2 atan((L + ipd) / 2z),
// FoV B = 2 atan((L - ipd) / 2z), with z the eyes' distance from the monitor.
TEST(Mirror, FieldsOfViewOfTheSymmetricStereoRegion) {
    const MirrorSetup s;
    const MirrorGeometry g = mirror_geometry(s);
    ASSERT_TRUE(g.valid) << g.why;
    const float z = g.left_eye.z, l = g.left_window;
    EXPECT_NEAR(g.fov_front_deg, glm::degrees(2 * std::atan((l + s.ipd) / (2 * z))), 0.02f);
    EXPECT_NEAR(g.fov_behind_deg, glm::degrees(2 * std::atan((l - s.ipd) / (2 * z))), 0.02f);
    EXPECT_GT(g.fov_front_deg, g.fov_behind_deg);
}

// The paper's second rule: with a small mirror the eyes come so close to the monitor that
// the mirror plane no longer passes between them and the left eye would look at the mirror.
TEST(Mirror, TheMirrorMustNotBlockTheLeftEye) {
    MirrorSetup s;
    s.mirror_width = 0.12f;
    s.left_window = 0.2f;
    const MirrorGeometry g = mirror_geometry(s);
    EXPECT_FALSE(g.valid);
    EXPECT_NE(std::string(g.why).find("blocks the left eye"), std::string::npos) << g.why;
    s.left_window.reset();
    const MirrorGeometry best = mirror_geometry(s);
    EXPECT_FALSE(best.valid);  // no left window works with a 0.12 m mirror on a 0.531 m display
    EXPECT_GT(std::string(best.why).size(), 10u);
}

}  // namespace cave
