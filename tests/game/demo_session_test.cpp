// Determinism of a whole headless session: same scene, seed and duration give the same
// state hash whatever the presentation rate or thread count.
#include "demo_session.hpp"

#include <gtest/gtest.h>

#include "cave/scene/components.hpp"
#include "cave/physics/soft_body.hpp"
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

TEST(DemoSession, TheBannerIsASoftBodyDrawnFromItsParticles) {
    SessionConfig config;
    config.scene = test::content("scenes/demo.json");
    config.seconds = 1.0;
    config.threads = 2;
    DemoSession session(config);
    session.run();
    int bodies = 0;
    session.world().view<SoftBody, MeshRenderer>().each([&](SoftBody& body, MeshRenderer& renderer) {
        ++bodies;
        const auto& particles = body.system->particles.position;
        const MeshPrimitive& prim = session.assets().get(renderer.mesh).primitives.at(0);
        ASSERT_EQ(prim.positions.size(), particles.size());
        float moved = 0;
        for (std::size_t i = 0; i < particles.size(); ++i) {
            EXPECT_EQ(prim.positions[i], particles[i]);  // the mesh is the particles
            moved = std::max(moved, std::abs(particles[i].z - (-0.8f)));
        }
        EXPECT_GT(moved, 0.05f);  // the breeze has blown it out of its plane
        EXPECT_GT(body.system->stretch.size(), 0u);
    });
    EXPECT_EQ(bodies, 1);
}

TEST(DemoSession, ABadSceneIsAConfigError) {
    SessionConfig config;
    config.scene = "/nonexistent/scene.json";
    EXPECT_THROW(DemoSession{config}, ConfigError);
}

}  // namespace cave
