// Determinism of a whole headless session: same scene, seed and duration give the same
// state hash whatever the presentation rate or thread count.
#include "cave/session/session.hpp"

#include <gtest/gtest.h>

#include "cave/scene/components.hpp"
#include "cave/gpio/gpio_extinguisher.hpp"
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
    return Session(config).run();
}
}  // namespace

TEST(Session, SameHashAtEveryFrameRate) {
    const SessionResult at60 = run(60, 1);
    EXPECT_EQ(at60.fixed_steps, 300u);
    EXPECT_EQ(at60.frames, 180u);
    for (double fps : {30.0, 120.0, 144.0}) {
        const SessionResult r = run(fps, 1);
        EXPECT_EQ(r.fixed_steps, 300u) << fps;
        EXPECT_EQ(r.state_hash, at60.state_hash) << fps << " Hz";
    }
}

TEST(Session, SameHashWhateverTheThreadCount) {
    const auto one = run(60, 1).state_hash;
    EXPECT_EQ(run(60, 2).state_hash, one);
    EXPECT_EQ(run(60, 4).state_hash, one);
}

TEST(Session, TheSceneActuallyMoves) { EXPECT_NE(run(60, 1, 1.0).state_hash, run(60, 1, 2.0).state_hash); }

TEST(Session, TheBannerIsASoftBodyDrawnFromItsParticles) {
    SessionConfig config;
    config.scene = test::content("scenes/demo.json");
    config.seconds = 1.0;
    config.threads = 2;
    Session session(config);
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

// The extinguisher's lever squeezed from `from` to `to` seconds while the trainee stands
// in front of the banner looking at it (the aim falls back to the view).
SessionConfig grabbing_session(double from, double to) {
    SessionConfig config;
    config.scene = test::content("scenes/demo.json");
    config.seconds = 2.0;
    config.threads = 2;
    config.input = SimulatedInput{[from, to] {
        std::vector<std::unique_ptr<Device>> devices;
        devices.push_back(make_scripted_gpio_extinguisher(7, GpioConfig{}, [from, to](Nanoseconds now) {
            const double t = static_cast<double>(now) * 1e-9;
            return ExtinguisherContacts{t >= from && t < to, false, false};
        }));
        return devices;
    }};
    ActionMapConfig& actions = config.actions = load_action_map(test::content("input/default.json"));
    {
        actions.head.channel.clear();
        actions.head.look_x.clear();
        actions.head.look_y.clear();
        actions.head.position = vec3(-2.6f, 2.2f, 3.0f);  // looking along -z at the banner's middle
        actions.aim.channel.clear();
        actions.aim.view_offset = vec3(0.0f);
    }
    return config;
}

std::vector<std::uint32_t> pinned_particles(Session& session) {
    std::vector<std::uint32_t> pinned;
    session.world().view<SoftBody>().each([&](SoftBody& body) {
        for (std::uint32_t i = 0; i < body.system->particles.size(); ++i)
            if (body.system->particles.inv_mass[i] == 0.0f) pinned.push_back(i);
    });
    return pinned;
}

TEST(Session, TheAimRayGrabsTheBannerWhileSprayIsHeldAndLetsGo) {
    Session held(grabbing_session(0.5, 10.0));
    held.run();
    const std::vector<std::uint32_t> pinned = pinned_particles(held);
    ASSERT_EQ(pinned.size(), 24u + 1u);  // the top row, and the particle in the hand
    const std::uint32_t grabbed = pinned.back();
    EXPECT_GE(grabbed, 24u);
    held.world().view<SoftBody>().each([&](SoftBody& body) {
        const vec3 p = body.system->particles.position[grabbed];
        EXPECT_NEAR(p.x, -2.6f, 0.13f);  // on the ray
        EXPECT_NEAR(p.y, 2.2f, 0.13f);
    });
    Session released(grabbing_session(0.5, 1.0));
    const SessionResult r = released.run();
    EXPECT_EQ(pinned_particles(released).size(), 24u);  // let go: its mass is back
    EXPECT_NE(r.state_hash, run(60, 2, 2.0).state_hash);  // and it was held for a while
}

TEST(Session, APrefabTheSceneHasAlreadyIsNotAddedTwice) {
    // --banner on the demo scene: its banner is the scene's own, not a second one.
    SessionConfig config;
    config.scene = test::content("scenes/demo.json");
    config.seconds = 0.1;
    const std::size_t alone = Session(config).world().entity_count();
    config.prefabs.push_back(test::content("prefabs/banner.json"));
    Session with(config);
    EXPECT_EQ(with.world().entity_count(), alone);
    int bodies = 0;
    with.world().view<SoftBody>().each([&](SoftBody&) { ++bodies; });
    EXPECT_EQ(bodies, 1);
    // Another scene gets it.
    config.scene = test::content("scenes/residential.json");
    Session other(config);
    bodies = 0;
    other.world().view<SoftBody>().each([&](SoftBody&) { ++bodies; });
    EXPECT_EQ(bodies, 1);
}

TEST(Session, ABadSceneIsAConfigError) {
    SessionConfig config;
    config.scene = "/nonexistent/scene.json";
    EXPECT_THROW(Session{config}, ConfigError);
}

}  // namespace cave
