// Physics prediction inside the game's particle effects (particle_prediction.hpp), on the
// build's trained models: what may matter to the game is never predicted, a predicted
// particle goes where the simulation would have taken it, the head brings particles back
// to the simulation, and it is all deterministic.
#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <memory>
#include <optional>

#include "cave/training/extinguisher.hpp"
#include "cave/training/fire_field.hpp"
#include "cave/training/flare_droplets.hpp"
#include "cave/training/predicted_effects.hpp"

namespace cave::training {
namespace {

std::shared_ptr<const predict::TrajectoryModel> model(const char* effect) {
    static std::map<std::string, std::shared_ptr<const predict::TrajectoryModel>> loaded;
    auto& m = loaded[effect];
    if (!m) m = std::make_shared<const predict::TrajectoryModel>(predict::TrajectoryModel::load(std::filesystem::path(CAVE_PREDICTION_DIR) / effect));
    return m;
}

// A 1 m x 1 m burning floor patch 3 m ahead of the nozzle (-z).
FireField patch_fire() {
    BurnableSurface s;
    s.name = "patch";
    s.origin = vec3(-0.5f, 0.0f, -3.5f);
    s.u = vec3(1, 0, 0);
    s.v = vec3(0, 0, 1);
    FireField f({s});
    f.ignite_nearest(vec3(0, 0, -3));
    for (int i = 0; i < 500; ++i) f.step(0.01f);  // 5 s: grown flames
    return f;
}

struct Sprayed {
    AgentAccount account;
    std::vector<std::vector<vec3>> positions;  // every step's
    std::uint64_t hash = 0;  // mid-spray (at the end every particle has gone)
    PredictionCounts counts;
};

// Water sprayed for 2 s along `aim` from 1.2 m up, then its particles' last 1.6 s; the head
// at `head`, which may move to `head_later` at 1 s.
Sprayed spray(vec3 aim, bool predicted, vec3 head, std::optional<vec3> head_later = {}) {
    const ExtinguisherSpec spec = extinguisher_spec("water-9l");
    AgentSpray s(spec, 5);
    if (predicted) s.enable_prediction(model("stream"), PredictionPolicy{}, 0.01f);
    FireField fire = patch_fire();
    Sprayed out;
    for (int step = 0; step < 360; ++step) {
        s.set_head(head_later && step >= 100 ? *head_later : head);
        // No floor to land on (-20 m): particles leave by age alone, the same ones on and off.
        s.step(0.01f, step < 200 ? spec.capacity_kg / spec.discharge_s * 0.01f : 0.0f, vec3(0, 1.2f, 0), aim, -20.0f, fire);
        out.positions.emplace_back(s.positions().begin(), s.positions().end());
        if (step == 150) out.hash = s.state_hash();
    }
    out.account = s.account();
    if (s.predictor()) out.counts = s.predictor()->counts();
    return out;
}

TEST(ParticlePrediction, TheStreamModelFitsWaterAndFoamOnly) {
    EXPECT_TRUE(stream_model_fits(extinguisher_spec("water-9l")));
    EXPECT_TRUE(stream_model_fits(extinguisher_spec("foam-9l")));
    EXPECT_FALSE(stream_model_fits(extinguisher_spec("powder-6kg")));
    EXPECT_FALSE(stream_model_fits(extinguisher_spec("wet-chemical-6l")));
}

TEST(ParticlePrediction, AStreamAtTheFireIsSimulatedAndPutsOnTheSameAgent) {
    // Aimed at the patch: every particle's rest meets the fire's columns, so none is
    // predicted and the fire gets exactly the agent it gets without prediction.
    const vec3 aim = glm::normalize(vec3(0.0f, -0.2f, -1.0f)), head(0, 1.7f, 0.4f);
    const Sprayed off = spray(aim, false, head), on = spray(aim, true, head);
    EXPECT_GT(on.counts.matched, 500u);
    EXPECT_EQ(on.counts.predicted, 0u);
    EXPECT_EQ(on.counts.kept_for_the_game, on.counts.matched);
    EXPECT_GT(off.account.on_base + off.account.on_tips, 0.01);
    EXPECT_EQ(on.account.on_base, off.account.on_base);
    EXPECT_EQ(on.account.on_tips, off.account.on_tips);
    EXPECT_EQ(on.account.on_fuel, off.account.on_fuel);
}

TEST(ParticlePrediction, AStreamThatMissesIsPredictedWhereTheSimulationTakesIt) {
    // Aimed away from the patch (+x, up): nearly every particle goes on the curve, and each
    // step's particles lie where the simulation puts them, within the paper's error.
    const vec3 aim = glm::normalize(vec3(1.0f, 0.3f, 0.2f)), head(0, 1.7f, 0.4f);
    const Sprayed off = spray(aim, false, head), on = spray(aim, true, head);
    EXPECT_GT(on.counts.predicted, 0.9 * static_cast<double>(on.counts.matched));
    EXPECT_EQ(on.account.on_base + on.account.on_tips + on.account.on_fuel, 0.0);
    EXPECT_EQ(on.account.used, off.account.used);
    double sum = 0, worst = 0;
    std::size_t n = 0;
    for (std::size_t step = 0; step < off.positions.size(); ++step) {
        ASSERT_EQ(on.positions[step].size(), off.positions[step].size()) << step;
        for (std::size_t i = 0; i < off.positions[step].size(); ++i, ++n) {
            const auto d = static_cast<double>(glm::length(on.positions[step][i] - off.positions[step][i]));
            sum += d, worst = std::max(worst, d);
        }
    }
    // The stream's tracks span ~8 m: the paper's worst mean error (0.036) would be ~0.3 m.
    EXPECT_LT(sum / static_cast<double>(n), 0.05) << "mean distance (m)";
    EXPECT_LT(worst, 0.5) << "worst distance (m)";
    EXPECT_EQ(spray(aim, true, head).hash, on.hash) << "deterministic";
    EXPECT_NE(on.hash, off.hash) << "the hash covers the predicted positions";
}

TEST(ParticlePrediction, TheHeadKeepsParticlesSimulatedAndBringsThemBack) {
    const vec3 aim = glm::normalize(vec3(1.0f, 0.3f, 0.2f));
    // A head standing in the stream's path 3 m out: the particles that pass it stay simulated.
    const Sprayed near = spray(aim, true, vec3(3.0f, 1.9f, 0.6f));
    EXPECT_GT(near.counts.kept_near_the_head, 100u);
    // A head that walks into the predicted stream at 1 s: particles near it go back to the
    // simulation, and carry on from where they were (no jump larger than a step's flight).
    const Sprayed moved = spray(aim, true, vec3(0, 1.7f, 0.4f), vec3(3.0f, 1.9f, 0.6f));
    EXPECT_GT(moved.counts.back_near_the_head, 0u);
    for (std::size_t step = 202; step < moved.positions.size(); ++step) {  // no more emitted: the survivors keep their places
        const auto& a = moved.positions[step - 1];
        const auto& b = moved.positions[step];
        // Particles die only at the front (the oldest): the back keeps its order.
        const std::size_t n = std::min(a.size(), b.size());
        for (std::size_t k = 1; k <= n && k <= 50; ++k) EXPECT_LT(glm::length(b[b.size() - k] - a[a.size() - k]), 0.2f) << step;
    }
}

TEST(ParticlePrediction, FlareDropletsPredictedStayOutOfTheSolidsAndFollowTheSimulation) {
    // A stove-high burst with a tall cupboard beside it: droplets heading for it are
    // simulated (and bounce off it), the others predicted; none ends inside it.
    PredictedEffect effect = flare_effect();
    const vec3 rim(0.0f, effect.physics.floor_below, 0.0f);
    const Aabb cupboard{vec3(0.4f, 0.0f, -0.4f), vec3(1.0f, 2.0f, 0.4f)};
    const std::vector<Collider> solids{{Collider::Kind::box, cupboard.min, cupboard.max, 0.0f, 0.9f}};
    const auto run = [&](bool predicted) {
        FlareDroplets d(effect.physics, solids);
        if (predicted) d.enable_prediction(model("flare"), PredictionPolicy{});
        d.set_head(vec3(-2.0f, 1.7f, 2.0f));
        Pcg32 rng = Pcg32::from_seed(3);
        d.burst(rim, FlareBurst{}, rng);
        std::vector<std::vector<vec3>> steps;
        for (std::size_t s = 0; s + 1 < effect.physics.samples; ++s) {
            d.step();
            std::vector<vec3> p;
            for (std::size_t i = 0; i < d.size(); ++i) p.push_back(d.position(i));
            steps.push_back(std::move(p));
        }
        return std::make_pair(steps, d.predictor() ? d.predictor()->counts() : PredictionCounts{});
    };
    const auto [off, none] = run(false);
    const auto [on, counts] = run(true);
    EXPECT_EQ(counts.matched, 300u);
    EXPECT_GT(counts.predicted, 100u);
    EXPECT_GT(counts.kept_for_the_game, 10u);
    const Aabb inner{cupboard.min + vec3(0.01f), cupboard.max - vec3(0.01f)};
    double sum = 0;
    std::size_t n = 0;
    for (std::size_t s = 0; s < on.size(); ++s) {
        ASSERT_EQ(on[s].size(), off[s].size());
        for (std::size_t i = 0; i < on[s].size(); ++i, ++n) {
            const vec3 p = on[s][i];
            EXPECT_FALSE(glm::all(glm::greaterThan(p, inner.min)) && glm::all(glm::lessThan(p, inner.max))) << "droplet " << i << " in the cupboard";
            EXPECT_GE(p.y, -1e-4f) << "under the floor";
            sum += static_cast<double>(glm::length(p - off[s][i]));
        }
    }
    EXPECT_LT(sum / static_cast<double>(n), 0.05) << "mean distance from the simulated droplets (m)";
}

}  // namespace
}  // namespace cave::training
