// The prediction paper's evaluation on our effects (../shared/seeds/physics-prediction.txt,
// Table 2): trained on a grid of impulses, tested on events not trained on -- 5 events x 3
// forces of 100 particles each, each particle simulated in full and predicted from its
// first 10 % -- the normalised track error within the paper's worst case, 0.036.
#include <gtest/gtest.h>

#include <fstream>

#include "cave/core/rng.hpp"
#include "cave/physics_predict/ballistic.hpp"
#include "cave/physics_predict/trajectory_model.hpp"
#include "test_paths.hpp"

namespace cave::predict {
namespace {

// The water extinguisher's stream (game/training's water-9l: 11 m/s, drag 0.6/s, full g).
BallisticEffect stream() {
    BallisticEffect e;
    e.samples = 160;  // its particles live 1.6 s
    e.drag_per_s = 0.6f;
    return e;
}
// Burning oil thrown out of a pan by water (a flare-up): droplets bouncing on the floor
// 0.9 m below the stove top.
BallisticEffect flare() {
    BallisticEffect e;
    e.samples = 150;
    e.drag_per_s = 1.5f;
    e.floor_below = 0.9f;
    return e;
}

std::vector<Track> grid(const BallisticEffect& e, float lo, float hi, std::size_t directions, std::size_t magnitudes) {
    std::vector<Track> tracks;
    for (const vec3& d : sphere_directions(directions))
        for (std::size_t m = 0; m < magnitudes; ++m)
            tracks.push_back(simulate_track(e, d * (lo + (hi - lo) * static_cast<float>(m) / static_cast<float>(magnitudes - 1))));
    return tracks;
}

float u(Pcg32& rng, float lo, float hi) { return static_cast<float>(rng.uniform(lo, hi)); }

struct Evaluation {
    double mean_error = 0, worst_error = 0;
};

// 5 events (a direction each) x 3 forces, 100 particles in a cone around the event's direction.
Evaluation evaluate(const BallisticEffect& e, const TrajectoryModel& model, float lo, float hi, float cone) {
    Pcg32 rng(7, 3);
    Evaluation out;
    int cases = 0;
    for (int event = 0; event < 5; ++event) {
        const vec3 axis = glm::normalize(vec3(u(rng, -1.0f, 1.0f), u(rng, -0.2f, 1.0f), u(rng, -1.0f, 1.0f)));
        for (int force = 0; force < 3; ++force) {
            const float speed = lo + (hi - lo) * (static_cast<float>(force) + 0.5f) / 3.0f;
            std::vector<Track> simulated, predicted;
            for (int p = 0; p < 100; ++p) {
                const vec3 d = glm::normalize(axis + vec3(u(rng, -cone, cone), u(rng, -cone, cone), u(rng, -cone, cone)));
                simulated.push_back(simulate_track(e, d * speed * u(rng, 0.9f, 1.1f)));
                const PredictedTrack t = model.match(simulated.back());
                Track track(e.samples);
                model.positions(t, track);
                predicted.push_back(track);
            }
            const double error = normalised_track_error(simulated, predicted, model.config().matched);
            out.mean_error += error;
            out.worst_error = std::max(out.worst_error, error);
            ++cases;
        }
    }
    out.mean_error /= cases;
    return out;
}

TrajectoryModelConfig config(const BallisticEffect& e) {
    TrajectoryModelConfig c;
    c.samples = e.samples;
    c.matched = e.samples / 10;
    return c;
}

TEST(TrajectoryModel, TheStreamIsPredictedWithinThePapersError) {
    const BallisticEffect e = stream();
    const TrajectoryModel model = TrajectoryModel::train(grid(e, 4.0f, 14.0f, 64, 6), config(e));
    const Evaluation ev = evaluate(e, model, 6.0f, 12.0f, 0.1f);
    RecordProperty("mean_error", std::to_string(ev.mean_error));
    std::printf("stream: mean %.4f worst %.4f, %zu support vectors\n", ev.mean_error, ev.worst_error, model.support_vectors());
    EXPECT_LE(ev.mean_error, 0.036);
}

TEST(TrajectoryModel, TheFlaresBouncingDropletsArePredictedWithinThePapersError) {
    const BallisticEffect e = flare();
    const TrajectoryModel model = TrajectoryModel::train(grid(e, 1.0f, 7.0f, 64, 6), config(e));
    const Evaluation ev = evaluate(e, model, 2.0f, 6.0f, 0.4f);
    std::printf("flare: mean %.4f worst %.4f, %zu support vectors\n", ev.mean_error, ev.worst_error, model.support_vectors());
    EXPECT_LE(ev.mean_error, 0.036);
}

TEST(TrajectoryModel, ASavedModelPredictsAsTheTrainedOne) {
    const BallisticEffect e = stream();
    const TrajectoryModel trained = TrajectoryModel::train(grid(e, 4.0f, 14.0f, 32, 4), config(e));
    const auto dir = test::output_dir("trajectory_model_saved");
    trained.save(dir);
    const TrajectoryModel loaded = TrajectoryModel::load(dir);
    const Track t = simulate_track(e, vec3(3.0f, 6.0f, -5.0f));
    const PredictedTrack a = trained.match(t), b = loaded.match(t);
    for (std::size_t s = 0; s < e.samples; s += 7) EXPECT_LT(glm::length(trained.position(a, s) - loaded.position(b, s)), 1e-4f) << s;
    // A damaged model file is named.
    std::ofstream(dir / "model.json") << R"({"format": "cave-trajectory-model-1", "samples": 160, "matched": 1})";
    try {
        (void)TrajectoryModel::load(dir);
        FAIL() << "a bad model loaded";
    } catch (const std::exception& ex) {
        EXPECT_NE(std::string(ex.what()).find("model.json"), std::string::npos) << ex.what();
        EXPECT_NE(std::string(ex.what()).find("matched"), std::string::npos) << ex.what();
    }
}

TEST(TrajectoryModel, ThePolynomialFormIsTheSupportVectorExpansion) {
    // match() evaluates each SVR as the explicit polynomial of its kernel: the same
    // function as libsvm's sum over the support vectors.
    const BallisticEffect e = flare();
    const TrajectoryModel model = TrajectoryModel::train(grid(e, 1.0f, 7.0f, 16, 3), config(e));
    for (const vec3 v : {vec3(1, 4, 2), vec3(-3, 1, 0.5f), vec3(0.2f, -2, 5)}) {
        const auto f = model.scaled_features(simulate_track(e, v));
        for (std::size_t j = 0; j < 27; ++j) {
            const double svr = model.svr_output(j, f), poly = model.polynomial_output(j, f);
            EXPECT_NEAR(poly, svr, 1e-9 * std::max(1.0, std::abs(svr))) << j;
        }
    }
}

TEST(TrajectoryModel, TheRemainingBoundsHoldTheRestOfTheTrack) {
    // What a session asks before it trusts a prediction: the box must hold where the
    // particle really goes from the match on (and not where it was before).
    const BallisticEffect e = flare();
    const TrajectoryModel model = TrajectoryModel::train(grid(e, 1.0f, 7.0f, 32, 4), config(e));
    const std::size_t from = model.config().matched;
    for (const vec3 v : {vec3(1, 4, 2), vec3(-3, 1, 0.5f), vec3(0.2f, 2, 5), vec3(4, 0.5f, -1)}) {
        const Track t = simulate_track(e, v);
        const Aabb box = model.remaining_bounds(model.match(t), from, 0.1f);
        for (std::size_t s = from; s < t.size(); ++s)
            EXPECT_TRUE(glm::all(glm::greaterThanEqual(t[s], box.min)) && glm::all(glm::lessThanEqual(t[s], box.max))) << s;
        EXPECT_FALSE(glm::all(glm::greaterThanEqual(t[0], box.min)) && glm::all(glm::lessThanEqual(t[0], box.max))) << "the start is behind it";
    }
}

TEST(TrajectoryModel, BadTrainingInputIsRefused) {
    const BallisticEffect e = stream();
    auto tracks = grid(e, 4.0f, 14.0f, 8, 2);
    TrajectoryModelConfig c = config(e);
    c.basis_degree = 40;
    EXPECT_THROW(TrajectoryModel::train(tracks, c), std::invalid_argument);
    c = config(e);
    c.samples = 500;  // longer than the tracks
    EXPECT_THROW(TrajectoryModel::train(tracks, c), std::invalid_argument);
}

}  // namespace
}  // namespace cave::predict
