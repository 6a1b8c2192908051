#include "cave/render/view_culling.hpp"

#include <gtest/gtest.h>

#include <vector>

#include "cave/core/view.hpp"
#include "cave/render/render_view.hpp"

namespace cave {
namespace {

// A 90-degree square view from the origin down -z, near 0.1, far 10.
RenderView ahead() {
    RenderView v;
    v.projection = glm::perspectiveRH_ZO(glm::radians(90.0f), 1.0f, 0.1f, 10.0f);
    return v;
}

Frustum frustum_of(const RenderView& v) { return frustum_from_clip(vulkan_clip_from_view(v) * v.view); }

TEST(ViewCulling, ASphereIsOutsideOnlyWhenWhollyBeyondAPlane) {
    const Frustum f = frustum_of(ahead());
    EXPECT_FALSE(outside(f, {vec3(0, 0, -5), 0.5f}));  // straight ahead
    EXPECT_TRUE(outside(f, {vec3(0, 0, 5), 0.5f}));  // behind the eye
    EXPECT_TRUE(outside(f, {vec3(-8, 0, -5), 0.5f}));  // far to the left of the 45-degree edge
    EXPECT_FALSE(outside(f, {vec3(-5.3f, 0, -5), 0.5f}));  // straddles the left edge: kept
    EXPECT_TRUE(outside(f, {vec3(0, 7, -5), 1.0f}));  // above
    EXPECT_FALSE(outside(f, {vec3(0, 0, -50), 1.0f}));  // beyond the far plane: kept (no far test)
    EXPECT_FALSE(outside(f, BoundingSphere{}));  // no bounds: never culled
}

TEST(ViewCulling, AMirroredViewCullsTheSameWorld) {
    RenderView mirrored = ahead();
    mirrored.flip_x = true;
    const Frustum f = frustum_of(mirrored);
    EXPECT_FALSE(outside(f, {vec3(-5.3f, 0, -5), 0.5f}));
    EXPECT_TRUE(outside(f, {vec3(8, 0, -5), 0.5f}));
    EXPECT_TRUE(outside(f, {vec3(-8, 0, -5), 0.5f}));
}

TEST(ViewCulling, AnOffAxisWallFrustumFromACaveHead) {
    // A CAVE wall 3 m wide at z = -1.5 seen from a head 1 m left of its centre.
    RenderView v;
    v.projection = glm::frustumRH_ZO(-0.5f * 0.1f / 1.5f, 2.5f * 0.1f / 1.5f, -1.5f * 0.1f / 1.5f, 1.5f * 0.1f / 1.5f, 0.1f, 100.0f);
    v.view = glm::translate(mat4(1.0f), vec3(1.0f, 0.0f, 0.0f));  // world -> eye: the eye sits at x = -1
    const Frustum f = frustum_of(v);
    EXPECT_FALSE(outside(f, {vec3(1.4f, 0, -1.5f), 0.05f}));  // near the wall's right edge
    EXPECT_TRUE(outside(f, {vec3(1.7f, 0, -1.5f), 0.05f}));  // just past it
    EXPECT_FALSE(outside(f, {vec3(-1.4f, 0, -1.5f), 0.05f}));
    EXPECT_TRUE(outside(f, {vec3(-1.7f, 0, -1.5f), 0.05f}));
}

TEST(ViewCulling, BoundsFollowTheInstanceTransform) {
    const std::vector<vec3> cube{{-1, -1, -1}, {1, 1, 1}, {1, -1, 1}};
    const BoundingSphere local = bounding_sphere(cube);
    EXPECT_NEAR(local.radius, std::sqrt(3.0f), 1e-5f);
    const mat4 model = glm::scale(glm::translate(mat4(1.0f), vec3(10, 0, 0)), vec3(1, 3, 1));
    const BoundingSphere world = transformed(local, model);
    EXPECT_NEAR(world.centre.x, 10.0f, 1e-5f);
    EXPECT_NEAR(world.radius, 3.0f * std::sqrt(3.0f), 1e-4f);  // by the largest axis scale
    EXPECT_FALSE(bounding_sphere(std::vector<vec3>{}).valid());
}

}  // namespace
}  // namespace cave
