#include "cave/scene/transform.hpp"

#include <gtest/gtest.h>

#include "cave/scene/components.hpp"

namespace cave {

namespace {
void expect_near(vec3 a, vec3 b, float eps = 1e-5f) {
    EXPECT_NEAR(a.x, b.x, eps);
    EXPECT_NEAR(a.y, b.y, eps);
    EXPECT_NEAR(a.z, b.z, eps);
}
Entity make(World& w, vec3 p, quat r = quat(1, 0, 0, 0), vec3 s = vec3(1)) {
    const Entity e = w.create();
    w.add<Transform>(e, p, r, s);
    return e;
}
}  // namespace

TEST(Transform, WorldMatricesComposeDownTheHierarchy) {
    World w;
    const Entity root = make(w, {1, 0, 0}, glm::angleAxis(glm::radians(90.0f), vec3(0, 1, 0)), vec3(2));
    const Entity child = make(w, {0, 0, -1});
    const Entity grandchild = make(w, {0, 1, 0});
    set_parent(w, child, root);
    set_parent(w, grandchild, child);
    update_world_transforms(w);
    // Child: root rotates -z into -x and scales by 2, then translates by +x.
    expect_near(w.get<Transform>(child).world_position(), {-1, 0, 0});
    expect_near(w.get<Transform>(grandchild).world_position(), {-1, 2, 0});
    EXPECT_FALSE(w.get<Transform>(grandchild).dirty());
}

TEST(Transform, ChangingAParentUpdatesOnlyWhatDependsOnIt) {
    World w;
    const Entity a = make(w, {0, 0, 0}), b = make(w, {0, 1, 0}), other = make(w, {5, 0, 0});
    set_parent(w, b, a);
    update_world_transforms(w);
    w.get<Transform>(a).set_position({3, 0, 0});
    EXPECT_TRUE(w.get<Transform>(a).dirty());
    EXPECT_FALSE(w.get<Transform>(b).dirty());  // the child is clean, its parent changed
    update_world_transforms(w);
    expect_near(w.get<Transform>(b).world_position(), {3, 1, 0});
    expect_near(w.get<Transform>(other).world_position(), {5, 0, 0});
}

TEST(Transform, ReparentKeepingWorldPose) {
    World w;
    const Entity p1 = make(w, {10, 0, 0});
    const Entity p2 = make(w, {0, 5, 0}, glm::angleAxis(glm::radians(45.0f), vec3(0, 0, 1)), vec3(0.5f));
    const Entity c = make(w, {1, 2, 3});
    set_parent(w, c, p1);
    update_world_transforms(w);
    const mat4 before = w.get<Transform>(c).world_matrix();
    set_parent(w, c, p2, /*keep_world_pose=*/true);
    update_world_transforms(w);
    const mat4 after = w.get<Transform>(c).world_matrix();
    for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j) EXPECT_NEAR(before[i][j], after[i][j], 1e-4f);
    // Without keeping the pose, the local values stay and the world pose moves.
    set_parent(w, c, p1, false);
    update_world_transforms(w);
    expect_near(w.get<Transform>(c).world_position(), w.get<Transform>(c).position() + vec3(10, 0, 0));
}

TEST(Transform, CyclesAndMissingTransformsAreRejected) {
    World w;
    const Entity a = make(w, {}), b = make(w, {}), c = make(w, {});
    set_parent(w, b, a);
    set_parent(w, c, b);
    EXPECT_THROW(set_parent(w, a, c), std::invalid_argument);
    EXPECT_THROW(set_parent(w, a, a), std::invalid_argument);
    const Entity bare = w.create();
    EXPECT_THROW(set_parent(w, bare, a), std::invalid_argument);
    EXPECT_EQ(w.get<Transform>(a).parent(), null_entity);
}

TEST(Transform, ChildrenKeepInsertionOrderAndDetachCleanly) {
    World w;
    const Entity p = make(w, {});
    std::vector<Entity> kids;
    for (int i = 0; i < 4; ++i) {
        kids.push_back(make(w, {}));
        set_parent(w, kids.back(), p);
    }
    EXPECT_EQ(children_of(w, p), kids);
    detach_from_parent(w, kids[1]);
    EXPECT_EQ(children_of(w, p), (std::vector<Entity>{kids[0], kids[2], kids[3]}));
    set_parent(w, kids[1], p);
    EXPECT_EQ(children_of(w, p).back(), kids[1]);
    detach_from_parent(w, kids[3]);  // from the middle after the move
    detach_from_parent(w, kids[1]);  // the last
    detach_from_parent(w, kids[0]);  // the first
    EXPECT_EQ(children_of(w, p), (std::vector<Entity>{kids[2]}));
}

TEST(Transform, DestroySubtreeRemovesDescendantsOnly) {
    World w;
    const Entity root = make(w, {}), a = make(w, {}), a1 = make(w, {}), b = make(w, {});
    set_parent(w, a, root);
    set_parent(w, a1, a);
    set_parent(w, b, root);
    EXPECT_EQ(subtree_of(w, root).size(), 4u);
    destroy_subtree(w, a);
    EXPECT_FALSE(w.alive(a));
    EXPECT_FALSE(w.alive(a1));
    EXPECT_TRUE(w.alive(b));
    EXPECT_EQ(children_of(w, root), (std::vector<Entity>{b}));
}

TEST(Transform, LocalMatrixRoundTripsThroughDecomposition) {
    Transform t({1, 2, 3}, glm::normalize(quat(0.9f, 0.1f, 0.3f, -0.2f)), {2, 3, 4});
    Transform u;
    u.set_local_matrix(t.local_matrix());
    expect_near(u.position(), t.position());
    expect_near(u.scale(), t.scale(), 1e-4f);
    EXPECT_NEAR(std::abs(glm::dot(u.rotation(), t.rotation())), 1.0f, 1e-5f);
}

TEST(Camera, ProjectionMatrices) {
    Camera c;
    c.yfov = glm::radians(90.0f);
    c.znear = 1;
    c.zfar = 10;
    const mat4 p = c.projection_matrix(2.0f);
    EXPECT_NEAR(p[1][1], 1.0f, 1e-6f);
    EXPECT_NEAR(p[0][0], 0.5f, 1e-6f);
    // Vulkan depth: near maps to 0, far to 1.
    const vec4 near_point = p * vec4(0, 0, -1, 1);
    const vec4 far_point = p * vec4(0, 0, -10, 1);
    EXPECT_NEAR(near_point.z / near_point.w, 0.0f, 1e-6f);
    EXPECT_NEAR(far_point.z / far_point.w, 1.0f, 1e-6f);
    c.zfar = 0;  // infinite
    EXPECT_TRUE(std::isfinite(c.projection_matrix(1.0f)[2][2]));
}

}  // namespace cave
