// PASS from device-level frames: the steps, their order, the locked-lever mistake, the sweep.
#include <gtest/gtest.h>

#include <cmath>

#include "cave/training/pass_detector.hpp"
#include "cave/training/score.hpp"

namespace cave::training {
namespace {

struct Drill {
    double pull_at = 1.0, aim_at = 2.0, squeeze_at = 3.0;
    double sweep_amplitude_m = 0.5;  // 0: a fixed aim
    double lever_early_at = -1;  // squeeze before the pull
    bool aim_high = false;
};

PassResult run(const Drill& d, double seconds = 10.0) {
    PassDetector detector;
    const double dt = 0.01;
    Aabb fire;
    fire.add(vec3(-0.5f, 0.0f, -3.0f));
    fire.add(vec3(0.5f, 0.0f, -2.5f));
    for (int k = 1; k <= static_cast<int>(seconds / dt); ++k) {
        const double t = k * dt;
        PassFrame f;
        f.time = t;
        f.holding = true;
        f.pin_pulled = t >= d.pull_at;
        const bool early = d.lever_early_at >= 0 && t >= d.lever_early_at && t < d.lever_early_at + 0.5;
        f.lever = early || t >= d.squeeze_at;
        f.discharging = f.lever && f.pin_pulled;
        f.nozzle = vec3(0, 1.1f, 0);
        const double swing = t >= d.squeeze_at ? d.sweep_amplitude_m * std::sin(2.0 * 3.14159 * 0.5 * (t - d.squeeze_at)) : 0.0;
        const vec3 target(static_cast<float>(swing), d.aim_high ? 2.5f : 0.1f, -2.75f);
        f.aim_direction = glm::normalize(target - f.nozzle);
        const bool aiming = t >= d.aim_at;
        f.aim.kind = aiming && !d.aim_high ? AgentHit::base : AgentHit::none;
        f.fire = fire;
        detector.update(f, dt);
    }
    return detector.result();
}

TEST(PassDetector, AllFourInOrder) {
    const PassResult r = run({});
    ASSERT_TRUE(r.pull && r.aim && r.squeeze && r.sweep);
    EXPECT_NEAR(*r.pull, 1.0, 0.011);
    EXPECT_NEAR(*r.aim, 2.0, 0.011);
    EXPECT_NEAR(*r.squeeze, 3.0, 0.011);
    EXPECT_GT(*r.sweep, 3.5);
    EXPECT_LT(*r.sweep, 6.0);
    EXPECT_TRUE(r.in_order());
    EXPECT_FALSE(r.squeezed_before_pull);
    ASSERT_TRUE(r.mean_standoff_m());
    EXPECT_NEAR(*r.mean_standoff_m(), 2.75, 0.05);
}

TEST(PassDetector, SqueezingTheLockedLeverIsFlagged) {
    Drill d;
    d.lever_early_at = 0.5;
    const PassResult r = run(d);
    ASSERT_TRUE(r.squeezed_before_pull);
    EXPECT_NEAR(*r.squeezed_before_pull, 0.5, 0.011);
    EXPECT_TRUE(r.in_order()) << "the drill itself still came in order afterwards";
}

TEST(PassDetector, AFixedAimIsNoSweep) {
    Drill d;
    d.sweep_amplitude_m = 0.0;
    const PassResult r = run(d);
    EXPECT_TRUE(r.squeeze);
    EXPECT_FALSE(r.sweep);
    EXPECT_FALSE(r.in_order());
}

TEST(PassDetector, AimingOverTheFlamesIsNeitherAimNorSweep) {
    Drill d;
    d.aim_high = true;
    const PassResult r = run(d);
    EXPECT_TRUE(r.pull);
    EXPECT_FALSE(r.aim);
    EXPECT_FALSE(r.sweep);
}

TEST(PassDetector, SqueezeBeforeAimIsOutOfOrder) {
    Drill d;
    d.aim_at = 4.0;
    const PassResult r = run(d);
    ASSERT_TRUE(r.aim && r.squeeze);
    EXPECT_FALSE(r.in_order());
}

TEST(Score, AGoodDrillScoresHighAMistakeCosts) {
    ScoreInput good;
    good.extinguished = true;
    good.knocked_down_share = 1;
    good.pass = run({});
    good.agent.used = 3.0;
    good.agent.on_base = 2.4;
    const Score g = score_session(good);
    EXPECT_GE(g.total, 95);
    ScoreInput bad = good;
    bad.pass = run([] {
        Drill d;
        d.lever_early_at = 0.5;
        return d;
    }());
    bad.rekindles = 2;
    EXPECT_EQ(score_session(bad).total, g.total - 16);
    ScoreInput evacuation = good;
    evacuation.evacuated_share = 0.5f;
    EXPECT_EQ(score_session(evacuation).total, g.total - 20) << "half the people out: half the outcome's 40";
    ScoreInput failed;
    failed.pass = run([] {
        Drill d;
        d.aim_high = true;
        return d;
    }());
    EXPECT_LT(score_session(failed).total, 30);
}

}  // namespace
}  // namespace cave::training
