// The crowd as an engine system in the entity world: stepped in fixed_update, drawn as
// instanced mannequins written in late_update.
#include <gtest/gtest.h>

#include "cave/core/job_system.hpp"
#include "cave/scene/assets.hpp"
#include "cave/visuals/crowd_mesh.hpp"

namespace cave {
namespace {

TEST(CrowdMesh, SteppedAtTheFixedStepAndDrawnEveryFrame) {
    auto crowd = std::make_shared<CrowdSystem>();
    for (int k = 0; k < 3; ++k) {
        AgentDesc d;
        d.position = {0.0f, static_cast<float>(k)};
        d.kind = AgentKind::walker;
        d.goal = vec2{20.0f, static_cast<float>(k)};
        d.emotion = k == 0 ? -1.0f : 0.0f;
        d.susceptibility = 0.0f;  // moods stay as set
        crowd->add_agent(d);
    }
    World world;
    AssetStore assets;
    const Entity e = spawn_crowd(world, assets, crowd);
    Schedule schedule;
    add_crowd_system(schedule);
    add_crowd_mesh_system(schedule);
    FixedStepClock clock;  // 10 ms steps
    JobSystem jobs(2);
    for (int frame = 0; frame < 60; ++frame) schedule.run_frame(world, clock, seconds_to_ns(1.0 / 60.0), &jobs);
    EXPECT_EQ(clock.steps_taken(), 100u);
    EXPECT_NEAR(crowd->time(), 1.0, 1e-4);
    const MeshInstances& instances = world.get<MeshInstances>(e);
    ASSERT_EQ(instances.instances.size(), 3u);
    for (std::size_t i = 0; i < 3; ++i) {
        const vec3 at(instances.instances[i].local[3]);
        EXPECT_NEAR(at.x, crowd->positions()[i].x, 1e-5f);
        EXPECT_NEAR(at.z, crowd->positions()[i].y, 1e-5f);
        EXPECT_GT(at.x, 1.0f);  // they walked
    }
    // Colour follows emotion: the sad agent blue, the neutral ones grey.
    EXPECT_GT(instances.instances[0].color.b, instances.instances[0].color.r + 0.3f);
    EXPECT_NEAR(instances.instances[1].color.r, instances.instances[1].color.b, 1e-4f);
    EXPECT_EQ(instances.instances[0].color, emotion_colour(crowd->emotions()[0], crowd->fears()[0], AgentKind::walker));
}

}  // namespace
}  // namespace cave
