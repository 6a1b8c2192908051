// The fire field: growth by adjacency and heat, knock-down at the base (not the tips),
// class A rekindles, class B flashbacks, determinism.
#include <gtest/gtest.h>

#include "cave/training/fire_field.hpp"

namespace cave::training {
namespace {

BurnableSurface floor_patch(FireClass c = FireClass::A, float width = 2.0f, float depth = 1.0f) {
    BurnableSurface s;
    s.name = "patch";
    s.origin = vec3(0, 0, 0);
    s.u = vec3(width, 0, 0);
    s.v = vec3(0, 0, -depth);
    s.fire_class = c;
    return s;
}

void run(FireField& f, float seconds, float dt = 0.01f) {
    for (float t = 0; t < seconds; t += dt) f.step(dt);
}

// Puts agent straight onto every burning cell at `height` above it, `kg_per_cell` each.
void douse(FireField& f, float height, float kg_per_cell, float cooling = 0.5f) {
    for (std::uint32_t i = 0; i < f.size(); ++i)
        if (f.cell_burning(i)) f.apply_agent(f.centres()[i] + vec3(0, height, 0), kg_per_cell, cooling);
}

TEST(FireField, CellsCoverTheSurfaces) {
    FireField f({floor_patch()});
    EXPECT_EQ(f.size(), 8u * 4u);
    EXPECT_NEAR(f.cell_area(0), 0.0625f, 1e-6f);
    EXPECT_FALSE(f.burning());
    EXPECT_TRUE(f.out());
}

TEST(FireField, BadSurfaceIsAnError) {
    BurnableSurface s = floor_patch();
    s.cell_size = 0;
    EXPECT_THROW(FireField({s}), std::invalid_argument);
}

TEST(FireField, GrowsFromOneCellByAdjacency) {
    FireField f({floor_patch()});
    f.ignite_nearest(vec3(1.0f, 0, -0.5f));
    EXPECT_EQ(f.stats().burning, 1u);
    run(f, 10.0f);
    const auto after10 = f.stats().burning;
    EXPECT_GT(after10, 1u);
    run(f, 30.0f);
    EXPECT_GT(f.stats().burning, after10);
    EXPECT_GT(f.stats().intensity_sum, 1.0f);
}

TEST(FireField, SpreadsFasterUpwards) {
    // The same patch lying flat and standing up (a curtain): the standing one burns more cells sooner.
    BurnableSurface wall = floor_patch();
    wall.v = vec3(0, 1.0f, 0);
    FireField flat({floor_patch()}), standing({wall});
    flat.ignite_nearest(vec3(1.0f, 0, -0.1f));
    standing.ignite_nearest(vec3(1.0f, 0.1f, 0));
    run(flat, 12.0f);
    run(standing, 12.0f);
    EXPECT_GT(standing.stats().burning, flat.stats().burning);
}

TEST(FireField, AgentAtTheBaseKnocksFlamesDownAtTheTipsHardly) {
    FireField base({floor_patch()}), tips({floor_patch()});
    for (FireField* f : {&base, &tips}) {
        f->ignite_nearest(vec3(1.0f, 0, -0.5f));
        run(*f, 20.0f);
    }
    const auto burning = base.stats().burning;
    ASSERT_EQ(tips.stats().burning, burning);
    ASSERT_GT(burning, 3u);
    const float tip_height = 0.9f * base.flame_height(base.ignite_nearest(vec3(1.0f, 0, -0.5f)));
    ASSERT_GT(tip_height, base.params().base_band_min_m);
    douse(base, 0.05f, 0.03f);
    douse(tips, tip_height, 0.03f);
    EXPECT_EQ(base.stats().burning, 0u) << "0.03 kg on a 1/16 m^2 cell is 0.48 kg/m^2 at the base";
    EXPECT_EQ(tips.stats().burning, burning) << "a tenth of it at the tips is not enough";
}

TEST(FireField, AgentAboveTheFlamesDoesNothing) {
    FireField f({floor_patch()});
    f.ignite_nearest(vec3(1.0f, 0, -0.5f));
    EXPECT_EQ(f.apply_agent(vec3(1.0f, 2.5f, -0.5f), 1.0f, 0.5f), AgentHit::none);
    EXPECT_EQ(f.stats().burning, 1u);
}

TEST(FireField, ClassARekindlesUnlessFullyOut) {
    FireField knocked({floor_patch()}), cooled({floor_patch()});
    for (FireField* f : {&knocked, &cooled}) {
        f->ignite_nearest(vec3(1.0f, 0, -0.5f));
        run(*f, 15.0f);
    }
    douse(knocked, 0.05f, 0.03f, 0.3f);  // knocked down, still hot
    EXPECT_FALSE(knocked.burning());
    EXPECT_FALSE(knocked.out()) << "the embers glow";
    // Keep agent on the cooled one until it is cold.
    const auto cells = cooled.size();
    douse(cooled, 0.05f, 0.03f, 0.3f);
    for (int k = 0; k < 20; ++k)
        for (std::uint32_t i = 0; i < cells; ++i) cooled.apply_agent(cooled.centres()[i] + vec3(0, 0.02f, 0), 0.01f, 0.3f);
    EXPECT_TRUE(cooled.out());
    run(knocked, 10.0f);
    run(cooled, 10.0f);
    EXPECT_TRUE(knocked.burning()) << "knocked-down embers flare up again";
    EXPECT_GT(knocked.stats().rekindles, 0u);
    EXPECT_TRUE(cooled.out());
    EXPECT_EQ(cooled.stats().rekindles, 0u);
}

TEST(FireField, ClassBFlashesBackWhenTheSweepIsTooSlow) {
    // A 2 m pool fully alight. A fast sweep covers it within the blanket's life; a slow one
    // leaves the first cells uncovered while the last still burn.
    auto pool = [] {
        FireField f({floor_patch(FireClass::B)});
        for (std::uint32_t i = 0; i < f.size(); ++i) f.ignite(i);
        return f;
    };
    auto sweep = [](FireField& f, float seconds) {
        const int columns = 8;
        for (int c = 0; c < columns; ++c) {
            for (std::uint32_t i = 0; i < f.size(); ++i)
                if (static_cast<int>(f.centres()[i].x / 0.25f) == c) f.apply_agent(f.centres()[i] + vec3(0, 0.05f, 0), 0.04f, 0.3f);
            run(f, seconds / columns);
        }
    };
    FireField fast = pool(), slow = pool();
    sweep(fast, 0.8f);
    sweep(slow, 16.0f);  // 2 s a column: the blanket (1.2 s) is gone while the next still burns
    run(fast, 3.0f);
    run(slow, 3.0f);
    EXPECT_EQ(fast.stats().flashbacks, 0u);
    EXPECT_TRUE(fast.out());
    EXPECT_GT(slow.stats().flashbacks, 0u);
    EXPECT_TRUE(slow.burning());
}

TEST(FireField, TraceFindsTheBaseTheTipsOrNothing) {
    FireField f({floor_patch()});
    const auto cell = f.ignite_nearest(vec3(1.0f, 0, -0.5f));
    run(f, 1.0f);
    const vec3 c = f.centres()[cell];
    const float h = f.flame_height(cell);
    ASSERT_GT(h, 0.5f);
    const vec3 eye(c.x - 2.5f, 1.1f, c.z);
    EXPECT_EQ(f.trace(eye, c + vec3(0, 0.1f, 0) - eye).kind, AgentHit::base);
    EXPECT_EQ(f.trace(eye, c + vec3(0, 0.9f * h, 0) - eye).kind, AgentHit::tip);
    EXPECT_EQ(f.trace(eye, c + vec3(0, h + 1.0f, 0) - eye).kind, AgentHit::none);
}

TEST(FireField, InstructorControls) {
    FireField f({floor_patch()});
    f.ignite_nearest(vec3(1.0f, 0, -0.5f));
    EXPECT_FALSE(f.force_rekindle(0)) << "nothing was knocked down yet";
    f.escalate(0.5f);
    f.step(0.01f);
    EXPECT_GT(f.stats().burning, 1u) << "escalating heats the neighbours past ignition";
    douse(f, 0.05f, 0.05f);
    EXPECT_FALSE(f.burning());
    EXPECT_TRUE(f.force_rekindle(3));
    EXPECT_TRUE(f.burning());
}

TEST(FireField, SameStepsSameState) {
    auto run_once = [] {
        FireField f({floor_patch(), floor_patch(FireClass::B, 1.0f, 1.0f)});
        f.ignite_nearest(vec3(0.5f, 0, -0.5f));
        run(f, 20.0f);
        douse(f, 0.1f, 0.01f);
        run(f, 5.0f);
        return f.state_hash();
    };
    EXPECT_EQ(run_once(), run_once());
}

}  // namespace
}  // namespace cave::training
