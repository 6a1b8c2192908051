// Determinism of a whole headless session: same scene, seed and duration give the same
// state hash whatever the presentation rate or thread count.
#include "demo_session.hpp"

#include <gtest/gtest.h>

#include "test_paths.hpp"

namespace cave {

namespace {
SessionResult run(double fps, unsigned threads, double seconds = 3.0) {
    SessionConfig config;
    config.scene = test::content("scenes/demo.json");
    config.fps = fps;
    config.threads = threads;
    config.seconds = seconds;
    return DemoSession(config).run();
}
}  // namespace

TEST(DemoSession, SameHashAtEveryFrameRate) {
    const SessionResult at60 = run(60, 1);
    EXPECT_EQ(at60.fixed_steps, 300u);
    EXPECT_EQ(at60.frames, 180u);
    for (double fps : {30.0, 120.0, 144.0}) {
        const SessionResult r = run(fps, 1);
        EXPECT_EQ(r.fixed_steps, 300u) << fps;
        EXPECT_EQ(r.state_hash, at60.state_hash) << fps << " Hz";
    }
}

TEST(DemoSession, SameHashWhateverTheThreadCount) {
    const auto one = run(60, 1).state_hash;
    EXPECT_EQ(run(60, 2).state_hash, one);
    EXPECT_EQ(run(60, 4).state_hash, one);
}

TEST(DemoSession, TheSceneActuallyMoves) {
    EXPECT_NE(run(60, 1, 1.0).state_hash, run(60, 1, 2.0).state_hash);
}

TEST(DemoSession, ABadSceneIsAConfigError) {
    SessionConfig config;
    config.scene = "/nonexistent/scene.json";
    EXPECT_THROW(DemoSession{config}, ConfigError);
}

}  // namespace cave
