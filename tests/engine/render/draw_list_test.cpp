// The CPU tier of the renderer: no Vulkan needed.
#include "cave/render/draw_list.hpp"

#include <gtest/gtest.h>

#include <limits>

#include "cave/scene/components.hpp"
#include "cave/scene/primitives.hpp"
#include "cave/scene/transform.hpp"

namespace cave {

namespace {
struct Fixture {
    World world;
    AssetStore assets;
    MeshHandle cube, plane;
    MaterialHandle red, glass;
    Fixture() {
        Mesh c;
        c.primitives.push_back(make_cube());
        compute_bounds(c);
        cube = assets.add(std::move(c));
        Mesh p;
        p.primitives.push_back(make_plane(4, 4));
        compute_bounds(p);
        plane = assets.add(std::move(p));
        Material r;
        r.base_color_factor = vec4(1, 0, 0, 1);
        red = assets.add(r);
        Material g;
        g.alpha_mode = AlphaMode::blend;
        glass = assets.add(g);
    }
    Entity add(MeshHandle mesh, MaterialHandle material, vec3 position) {
        const Entity e = world.create();
        world.add<Transform>(e, position);
        world.add<MeshRenderer>(e, MeshRenderer{mesh, material, true});
        return e;
    }
};
}  // namespace

TEST(DrawList, GroupsIdenticalMeshAndMaterialIntoInstancedBatches) {
    Fixture f;
    f.add(f.cube, f.red, {0, 0, 0});
    f.add(f.plane, {}, {0, -1, 0});
    f.add(f.cube, f.red, {2, 0, 0});
    f.add(f.cube, {}, {4, 0, 0});
    f.add(f.cube, f.red, {6, 0, 0});
    update_world_transforms(f.world);
    DrawList list;
    build_draw_list(f.world, f.assets, list);
    ASSERT_EQ(list.instances.size(), 5u);
    ASSERT_EQ(list.batches.size(), 3u);  // red cubes, plain cube, plane
    std::uint32_t total = 0;
    for (const auto& b : list.batches) {
        total += b.instance_count;
        if (b.mesh == f.cube && b.material == f.red) {
            EXPECT_EQ(b.instance_count, 3u);
            // Instances keep entity order: x = 0, 2, 6.
            EXPECT_FLOAT_EQ(list.instances[b.first_instance + 2].model[3].x, 6.0f);
        }
    }
    EXPECT_EQ(total, 5u);
    EXPECT_EQ(list.triangles, 4u * 12u + 2u);
    EXPECT_FLOAT_EQ(list.bounds.max.x, 6.5f);
}

TEST(DrawList, BlendedBatchesComeLastAndHiddenOnesAreSkipped) {
    Fixture f;
    f.add(f.cube, f.glass, {0, 0, 0});
    f.add(f.cube, f.red, {1, 0, 0});
    const Entity hidden = f.add(f.plane, f.red, {0, 0, 0});
    f.world.get<MeshRenderer>(hidden).visible = false;
    update_world_transforms(f.world);
    DrawList list;
    build_draw_list(f.world, f.assets, list);
    ASSERT_EQ(list.batches.size(), 2u);
    EXPECT_FALSE(list.batches[0].blended);
    EXPECT_TRUE(list.batches[1].blended);
}

TEST(DrawList, MeshInstancesBecomeOneBatchWithTheirColours) {
    Fixture f;
    const Entity crowd = f.world.create();
    f.world.add<Transform>(crowd, vec3(10, 0, 0));
    MeshInstances m;
    m.mesh = f.cube;
    for (int i = 0; i < 1000; ++i) m.instances.push_back({glm::translate(mat4(1.0f), vec3(static_cast<float>(i), 0, 0)), vec4(0, 1, 0, 1)});
    f.world.add<MeshInstances>(crowd, std::move(m));
    update_world_transforms(f.world);
    DrawList list;
    build_draw_list(f.world, f.assets, list);
    ASSERT_EQ(list.batches.size(), 1u);
    EXPECT_EQ(list.batches[0].instance_count, 1000u);
    EXPECT_FLOAT_EQ(list.instances[999].model[3].x, 1009.0f);  // parent transform applied
    EXPECT_EQ(list.instances[0].color, vec4(0, 1, 0, 1));
}

TEST(DrawList, LightsPointTowardsTheLight) {
    Fixture f;
    const Entity sun = f.world.create();
    // Rotated -90 degrees about x: the light's -z shines straight down.
    f.world.add<Transform>(sun, vec3(0), glm::angleAxis(glm::radians(-90.0f), vec3(1, 0, 0)));
    f.world.add<Light>(sun, Light{Light::Type::directional, vec3(1, 1, 1), 2.0f});
    const Entity lamp = f.world.create();
    f.world.add<Transform>(lamp, vec3(1, 2, 3));
    f.world.add<Light>(lamp, Light{Light::Type::point, vec3(1, 0.5f, 0), 1.0f, 5.0f});
    update_world_transforms(f.world);
    DrawList list;
    build_draw_list(f.world, f.assets, list);
    ASSERT_EQ(list.lights.directional_direction.size(), 1u);
    EXPECT_NEAR(list.lights.directional_direction[0].y, 1.0f, 1e-5f);
    EXPECT_EQ(list.lights.directional_color[0], vec3(2.0f));
    ASSERT_EQ(list.lights.point_position.size(), 1u);
    EXPECT_EQ(list.lights.point_position[0], vec4(1, 2, 3, 5));
}

TEST(DrawList, AlphaSpritesSortFarthestFirstAndTiesKeepTheirOrder) {
    const vec3 eye(1, 0, 0);
    std::vector<ParticleInstance> sprites;
    const auto add = [&](vec3 p, float tag) { sprites.push_back({vec4(p, 0.1f), vec4(tag)}); };
    add({1, 0, -1}, 0);  // 1 m
    add({1, 0, -5}, 1);  // 5 m
    add({1, 3, 0}, 2);  // 3 m
    add({-2, 0, 0}, 3);  // 3 m, emitted after its twin: drawn after it
    add({1, 0, 1}, 4);  // 1 m
    add({1, std::numeric_limits<float>::quiet_NaN(), 0}, 5);  // nonsense: last, not a broken order
    std::vector<ParticleInstance> sorted;
    std::vector<std::uint64_t> keys;
    sort_back_to_front(sprites, eye, sorted, keys);
    ASSERT_EQ(sorted.size(), sprites.size());
    std::vector<float> order;
    for (const ParticleInstance& p : sorted) order.push_back(p.color.x);
    EXPECT_EQ(order, (std::vector<float>{1, 2, 3, 0, 4, 5}));
    sort_back_to_front({}, eye, sorted, keys);
    EXPECT_TRUE(sorted.empty());
}

TEST(DrawList, ReusedListStartsClean) {
    Fixture f;
    f.add(f.cube, f.red, {0, 0, 0});
    update_world_transforms(f.world);
    DrawList list;
    build_draw_list(f.world, f.assets, list);
    build_draw_list(f.world, f.assets, list);
    EXPECT_EQ(list.instances.size(), 1u);
    EXPECT_EQ(list.batches.size(), 1u);
}

}  // namespace cave
