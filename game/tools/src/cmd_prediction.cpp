// `cave train-prediction` and `cave predict-check`: physics prediction after Dupre,
// Argyriou and Greenhill (../shared/seeds/physics-prediction.txt; engine/physics_predict)
// for the game's particle effects (game/training/predicted_effects.hpp). The build trains
// the models like it makes the sounds; predict-check runs the paper's evaluation.
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>

#include "cave/core/config.hpp"
#include "cave/core/rng.hpp"
#include "cave/options/args.hpp"
#include "cave/options/bench_stats.hpp"
#include "cave/options/content_paths.hpp"
#include "cave/training/building.hpp"
#include "cave/training/extinguisher.hpp"
#include "cave/training/fire_field.hpp"
#include "cave/training/flare_droplets.hpp"
#include "cave/training/kitchen.hpp"
#include "cave/training/scenario.hpp"
#include "cave/tools/tool_commands.hpp"
#include "cave/training/predicted_effects.hpp"
#include "cave/visuals/svg_chart.hpp"

namespace cave {

namespace {

using predict::Track;

constexpr const char* train_usage = R"(usage: cave train-prediction --out DIR [--effect stream|flare] [--json]

Trains the physics prediction models (docs/physics.md, "Predicted particles"): each effect
simulated under a grid of impulses (directions on a sphere x magnitudes), each track's
curve fitted, and one support vector regression per coefficient (libsvm, a polynomial
kernel) learning it from the track's first 10 %. Writes DIR/EFFECT/ (model.json and the
SVR files) for every effect, or the one named. Deterministic: the same build trains the
same models. The build runs it into build/content/models/prediction.

exit status: 0 written, 1 an error (named), 2 usage error.
)";

constexpr const char* check_usage = R"(usage: cave predict-check --effect stream|flare [--model DIR] [--json OUT] [--svg OUT] [--runs N] [--seed N]
                          [--fire SCENARIO [--content DIR]]

The paper's evaluation (its Table 2 and Fig. 2) on events the model was not trained on:
5 events x 3 forces, 100 particles each, every particle simulated in full and predicted
from its first 10 %. Reports the normalised track error per case (the mean Euclidean
distance between predicted and simulated positions over the predicted samples, over the
diagonal of the box holding the simulated tracks), the CPU time of simulating the
particles against predicting them (the first 10 % simulated, the match, the curve
evaluated every step; medians of --runs), and writes the energy over time of one event
simulated and predicted as an SVG (--svg, default beside --json).

JSON: {"effect", "cases": [{"force", "speed_m_s", "error", "simulated_ms", "predicted_ms",
"matching_ms"}], "mean_error", "simulated_ms", "predicted_ms", "ratio"}.

options:
  --effect E     stream (the water extinguisher's) or flare (a flare-up's oil droplets)
  --model DIR    the trained model (default: the build's, content/models/prediction/E
                 beside the program)
  --json OUT     write the results as JSON
  --svg OUT      the energy curves (default: OUT of --json with .svg)
  --runs N       timing runs per case (default 5; the median is reported)
  --seed N       the test events' seed (default 7)
  --fire S       also time them as the game's spray runs: the particles leave from the
                 scenario's stand-off point, and every simulated particle-step asks the
                 scenario's fire field about the agent (FireField::apply_agent, a fresh
                 copy each run); a predicted particle only tests its curve against the
                 burning box (what the switch back to simulation would need). Adds
                 "simulated_fire_ms", "predicted_fire_ms" and "ratio_fire".
  --session S    also time the effect as a session runs it, through the game's classes,
                 prediction off against on (particle_prediction.hpp's switch, the
                 scenario's "predicted" policy): the stream as water-9l sprayed 3 s from
                 S's stand-off point along each event's direction (AgentSpray, the fire
                 field asked about every simulated particle), the flare as a burst of 300
                 droplets out of S's pan (FlareDroplets, bouncing off its solids). Adds
                 "session": {"simulated_ms", "predicted_ms", "ratio", "particles",
                 "predicted", "kept_for_the_game", "kept_near_the_head", "events": [...]},
                 and the same with every particle predicted after its match whatever
                 it meets (what a predicted particle costs where prediction applies):
                 "all_predicted_ms", "ratio_all_predicted".
)";

std::filesystem::path default_model_dir(const std::string& effect) {
    std::error_code ec;
    const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
    return (ec ? std::filesystem::path("build/bin/cave") : exe).parent_path().parent_path() / "content" / "models" / "prediction" / effect;
}

double ms_since(std::chrono::steady_clock::time_point t) {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t).count();
}

// Kinetic and potential energy of unit-mass particles per sample (the paper's Fig. 2).
std::vector<double> energy(const std::vector<Track>& tracks, const predict::BallisticEffect& e) {
    std::vector<double> out(e.samples, 0.0);
    for (const Track& t : tracks)
        for (std::size_t s = 1; s < t.size() && s < e.samples; ++s) {
            const vec3 v = (t[s] - t[s - 1]) / e.dt;
            out[s] += 0.5 * static_cast<double>(glm::dot(v, v)) + static_cast<double>(e.gravity * t[s].y);
        }
    if (e.samples > 1) out[0] = out[1];
    return out;
}

struct Case {
    int event = 0, force = 0;
    float speed = 0;
    std::vector<vec3> v0;  // the particles' velocities
};

std::vector<Case> test_cases(const training::PredictedEffect& effect, std::uint64_t seed) {
    Pcg32 rng = Pcg32::from_seed(seed);
    const auto u = [&](float lo, float hi) { return static_cast<float>(rng.uniform(lo, hi)); };
    std::vector<Case> cases;
    for (int event = 0; event < 5; ++event) {
        const vec3 axis = glm::normalize(vec3(u(-1.0f, 1.0f), u(-0.2f, 1.0f), u(-1.0f, 1.0f)));
        for (int force = 0; force < 3; ++force) {
            Case c{
                event, force, effect.test_speed_lo + (effect.test_speed_hi - effect.test_speed_lo) * (static_cast<float>(force) + 0.5f) / 3.0f, {}};
            for (int p = 0; p < 100; ++p) {
                const vec3 d = glm::normalize(axis + vec3(u(-effect.cone, effect.cone), u(-effect.cone, effect.cone), u(-effect.cone, effect.cone)));
                c.v0.push_back(d * c.speed * u(0.9f, 1.1f));
            }
            cases.push_back(std::move(c));
        }
    }
    return cases;
}

// One test case timed as predict-check's table has it (medians of `runs`): every particle
// simulated in full into `simulated`; predicted into `predicted` (the first 10 % simulated,
// the match, the curve every step).
struct CaseTimes {
    double simulated_ms = 0, predicted_ms = 0, matching_ms = 0;
};
CaseTimes time_case(const predict::BallisticEffect& e, const predict::TrajectoryModel& model, const Case& c, int runs, std::vector<Track>& simulated,
                    std::vector<Track>& predicted) {
    const std::size_t matched = model.config().matched, samples = e.samples;
    std::vector<double> simulated_ms, predicted_ms, matching_ms;
    for (int run = 0; run < runs; ++run) {
        auto t0 = std::chrono::steady_clock::now();
        std::vector<vec3> p(c.v0.size(), vec3(0.0f)), v = c.v0;
        for (std::size_t s = 0; s < samples; ++s) {
            for (std::size_t i = 0; i < p.size(); ++i) simulated[i][s] = p[i];
            predict::step_particles(e, p, v);
        }
        simulated_ms.push_back(ms_since(t0));
        t0 = std::chrono::steady_clock::now();
        std::vector<vec3> q(c.v0.size(), vec3(0.0f)), w = c.v0;
        for (std::size_t s = 0; s < matched; ++s) {
            for (std::size_t i = 0; i < q.size(); ++i) predicted[i][s] = q[i];
            predict::step_particles(e, q, w);
        }
        const auto t_match = std::chrono::steady_clock::now();
        std::vector<predict::PredictedTrack> curves;
        curves.reserve(q.size());
        for (std::size_t i = 0; i < q.size(); ++i) curves.push_back(model.match(std::span<const vec3>(predicted[i]).first(matched)));
        matching_ms.push_back(ms_since(t_match));
        for (std::size_t s = matched; s < samples; ++s)
            for (std::size_t i = 0; i < q.size(); ++i) predicted[i][s] = model.position(curves[i], s);
        predicted_ms.push_back(ms_since(t0));
    }
    return {median(simulated_ms), median(predicted_ms), median(matching_ms)};
}

// --fire: a scenario's fire field and where its trainee stands to fight it.
struct FireSetup {
    training::FireField field;
    vec3 nozzle{0.0f};
    Aabb burning;
};

// The case timed as the game's spray runs: every simulated particle-step also asks the fire
// field (a fresh copy each run); a predicted particle only tests its curve against the
// burning box. Medians of `runs`: (simulated ms, predicted ms).
std::pair<double, double> time_case_with_fire(const predict::BallisticEffect& e, const predict::TrajectoryModel& model, const Case& c, int runs,
                                              const FireSetup& fire) {
    const std::size_t matched = model.config().matched, samples = e.samples;
    const float particle_kg = 9.0f / (60.0f * 500.0f);  // water-9l: 9 kg over 60 s at 500 particles/s
    std::vector<double> simulated_ms, predicted_ms;
    for (int run = 0; run < runs; ++run) {
        training::FireField field = fire.field;
        auto t0 = std::chrono::steady_clock::now();
        std::vector<vec3> p(c.v0.size(), vec3(0.0f)), v = c.v0;
        std::size_t hits = 0;
        for (std::size_t s = 0; s < samples; ++s) {
            predict::step_particles(e, p, v);
            for (const vec3& q : p) hits += field.apply_agent(fire.nozzle + q, particle_kg, 1.0f) != training::AgentHit::none;
        }
        simulated_ms.push_back(ms_since(t0));
        field = fire.field;
        t0 = std::chrono::steady_clock::now();
        std::vector<vec3> q(c.v0.size(), vec3(0.0f)), w = c.v0;
        std::vector<Track> first(c.v0.size(), Track(matched));
        for (std::size_t s = 0; s < matched; ++s) {
            for (std::size_t i = 0; i < q.size(); ++i) first[i][s] = q[i];
            predict::step_particles(e, q, w);
            for (const vec3& x : q) hits += field.apply_agent(fire.nozzle + x, particle_kg, 1.0f) != training::AgentHit::none;
        }
        std::vector<predict::PredictedTrack> curves;
        for (std::size_t i = 0; i < q.size(); ++i) curves.push_back(model.match(first[i]));
        std::size_t inside = 0;
        const Aabb& b = fire.burning;
        for (std::size_t s = matched; s < samples; ++s)
            for (std::size_t i = 0; i < q.size(); ++i) {
                const vec3 x = fire.nozzle + model.position(curves[i], s);
                inside += !b.empty() && glm::all(glm::greaterThanEqual(x, b.min)) && glm::all(glm::lessThanEqual(x, b.max));
            }
        predicted_ms.push_back(ms_since(t0));
        if (hits + inside == 0xFFFFFFFFu) std::printf(" ");  // keeps the loops' results alive
    }
    return {median(simulated_ms), median(predicted_ms)};
}

// --session: the effect timed as a session runs it, through the game's own classes, with
// prediction off (every particle simulated) and on (particle_prediction.hpp's switch):
// the stream as AgentSpray sprays water-9l from the scenario's stand-off point along each
// test event's direction for 3 s, asking the fire field about every simulated particle;
// the flare as FlareDroplets throws bursts out of the kitchen's pan, bouncing off the
// solids near the stove. The head stands 1.7 m up at the stand-off point.
struct SessionRun {
    double ms = 0;
    std::uint64_t particle_steps = 0;
    training::PredictionCounts counts;
};

struct SessionSetup {
    training::Scenario scenario;
    training::FireField field;
    vec3 stand{0.0f}, head{0.0f};
    std::vector<Collider> solids;
    float floor_y = 0;
};

SessionSetup session_setup(const std::filesystem::path& scenario_file) {
    SessionSetup s{training::load_scenario(scenario_file), training::FireField({}, {}), {}, {}, {}, 0};
    s.field = training::FireField(s.scenario.burnables, s.scenario.fire);
    for (const vec3& p : s.scenario.ignite_at) s.field.ignite_nearest(p);
    s.stand = vec3(s.scenario.standoff.position.x, 0.0f, s.scenario.standoff.position.y);
    s.head = s.stand + vec3(0.0f, 1.7f, 0.0f);
    if (s.scenario.kitchen) {
        const training::Building building(s.scenario);
        std::vector<Aabb> solids;
        for (std::size_t b = 0; b < building.boxes().size(); ++b) {
            const training::Box3& box = building.boxes()[b];
            if (box.name == s.scenario.kitchen->stove) s.floor_y = box.min.y;
            if (building.solid(b)) solids.push_back({box.min, box.max});
        }
        for (const Collider& c : training::kitchen_colliders(*s.scenario.kitchen, solids, s.floor_y))
            if (c.kind == Collider::Kind::box) s.solids.push_back(c);
    }
    return s;
}

SessionRun run_stream(const SessionSetup& setup, const std::shared_ptr<const predict::TrajectoryModel>& model, vec3 aim,
                      const training::PredictionPolicy& policy) {
    const training::ExtinguisherSpec spec = training::extinguisher_spec("water-9l");
    training::AgentSpray spray(spec, 11);
    if (model) spray.enable_prediction(model, policy, 0.01f);
    spray.set_head(setup.head);
    training::FireField field = setup.field;
    const vec3 nozzle = setup.head + vec3(0.0f, -0.5f, 0.0f) + 0.5f * glm::normalize(vec3(aim.x, 0.0f, aim.z));
    const float kg = spec.capacity_kg / spec.discharge_s * 0.01f;
    SessionRun run;
    const auto t0 = std::chrono::steady_clock::now();
    for (int step = 0; step < 460; ++step) {  // 3 s of spraying, then its last particles' 1.6 s
        spray.step(0.01f, step < 300 ? kg : 0.0f, nozzle, aim, setup.floor_y, field);
        run.particle_steps += spray.size();
    }
    run.ms = ms_since(t0);
    if (spray.predictor()) run.counts = spray.predictor()->counts();
    return run;
}

SessionRun run_flare(const SessionSetup& setup, const std::shared_ptr<const predict::TrajectoryModel>& model, std::uint64_t seed,
                     const training::PredictionPolicy& policy) {
    training::PredictedEffect effect = training::flare_effect();
    const vec3 rim = setup.scenario.kitchen->pan.rim_centre;
    effect.physics.floor_below = rim.y - setup.floor_y;
    training::FlareDroplets droplets(effect.physics, setup.solids);
    if (model) droplets.enable_prediction(model, policy);
    droplets.set_head(setup.head);
    Pcg32 rng = Pcg32::from_seed(seed);
    SessionRun run;
    const auto t0 = std::chrono::steady_clock::now();
    droplets.burst(rim, training::FlareBurst{}, rng);
    for (std::size_t step = 0; step < effect.physics.samples; ++step) {
        droplets.step();
        run.particle_steps += droplets.size();
    }
    run.ms = ms_since(t0);
    if (droplets.predictor()) run.counts = droplets.predictor()->counts();
    return run;
}

Json time_in_session(const std::string& effect, const std::shared_ptr<const predict::TrajectoryModel>& model, const std::filesystem::path& scenario,
                     const std::vector<Case>& cases, int runs) {
    const SessionSetup setup = session_setup(scenario);
    if (effect == "flare" && !setup.scenario.kitchen)
        throw cli::UsageError("--session: the flare needs a scenario with a kitchen (its pan and solids): " + scenario.string());
    const training::PredictionPolicy policy = setup.scenario.predicted ? setup.scenario.predicted->policy : training::PredictionPolicy{};
    Json events = Json::array();
    double off_total = 0, on_total = 0, all_total = 0;
    training::PredictionCounts counts;
    std::uint64_t steps_off = 0;
    for (const Case& c : cases) {
        if (c.force != 0) continue;  // one run per event: the session's own speeds
        std::vector<double> off_ms, on_ms, all_ms;
        SessionRun off, on, all;
        training::PredictionPolicy everything = policy;
        everything.predict_everything = true;
        const auto run = [&](const std::shared_ptr<const predict::TrajectoryModel>& m, const training::PredictionPolicy& p) {
            const vec3 aim = glm::normalize(c.v0.front());
            return effect == "stream" ? run_stream(setup, m, aim, p) : run_flare(setup, m, 100 + static_cast<std::uint64_t>(c.event), p);
        };
        for (int r = 0; r < runs; ++r) {
            off = run(nullptr, policy);
            on = run(model, policy);
            all = run(model, everything);
            off_ms.push_back(off.ms);
            on_ms.push_back(on.ms);
            all_ms.push_back(all.ms);
        }
        const double a = median(off_ms), b = median(on_ms), every = median(all_ms);
        off_total += a, on_total += b, all_total += every, steps_off += off.particle_steps;
        counts.matched += on.counts.matched, counts.predicted += on.counts.predicted;
        counts.kept_for_the_game += on.counts.kept_for_the_game, counts.kept_near_the_head += on.counts.kept_near_the_head;
        counts.back_near_the_head += on.counts.back_near_the_head;
        events.push_back({{"event", c.event},
                          {"simulated_ms", a},
                          {"predicted_ms", b},
                          {"ratio", a > 0 ? b / a : 0.0},
                          {"all_predicted_ms", every},
                          {"particles", on.counts.matched},
                          {"predicted", on.counts.predicted},
                          {"kept_for_the_game", on.counts.kept_for_the_game},
                          {"kept_near_the_head", on.counts.kept_near_the_head},
                          {"back_near_the_head", on.counts.back_near_the_head}});
    }
    const double ratio = off_total > 0 ? on_total / off_total : 0.0, ratio_all = off_total > 0 ? all_total / off_total : 0.0;
    std::printf(
        "in a session (%s): every particle simulated %.3f ms, predicted where it cannot matter %.3f ms: ratio %.2f; %.0f %% of the particles "
        "predicted (median of %d runs)\n",
        scenario.stem().string().c_str(), off_total, on_total, ratio,
        counts.matched ? 100.0 * static_cast<double>(counts.predicted) / static_cast<double>(counts.matched) : 0.0, runs);
    std::printf("  every particle predicted after its match (what prediction costs where it applies): %.3f ms: ratio %.2f\n", all_total, ratio_all);
    return {{"scenario", scenario.stem().string()},
            {"events", events},
            {"simulated_ms", off_total},
            {"predicted_ms", on_total},
            {"ratio", ratio},
            {"all_predicted_ms", all_total},
            {"ratio_all_predicted", ratio_all},
            {"simulated_ns_per_particle_step", steps_off ? 1e6 * off_total / static_cast<double>(steps_off) : 0.0},
            {"particles", counts.matched},
            {"predicted", counts.predicted},
            {"kept_for_the_game", counts.kept_for_the_game},
            {"kept_near_the_head", counts.kept_near_the_head},
            {"back_near_the_head", counts.back_near_the_head}};
}

// The paper's Fig. 2 for one event: energy over time, simulated and predicted.
void write_energy_svg(const std::string& file, const std::string& effect, const predict::BallisticEffect& e, const std::vector<double>& simulated,
                      const std::vector<double>& predicted) {
    LineChart chart;
    chart.title = "Energy over time, " + effect + " (event 1, force 3): simulated and predicted from the first 10 %";
    chart.x_label = "time (s)";
    chart.y_label = "energy per unit mass, summed over 100 particles (J/kg)";
    ChartSeries a{"simulated", {}}, b{"predicted", {}};
    for (std::size_t s = 0; s < e.samples; ++s) {
        chart.x.push_back(static_cast<double>(s) * static_cast<double>(e.dt));
        a.y.push_back(simulated[s]);
        b.y.push_back(predicted[s]);
    }
    chart.series = {a, b};
    std::ofstream(file) << render_svg(chart);
}

}  // namespace

int cmd_train_prediction(const std::vector<std::string>& argv) {
    const cli::Args args(argv, {{"out", "effect"}, {"help", "json"}, 0});
    if (args.flag("help")) {
        std::cout << train_usage;
        return 0;
    }
    const auto out = args.value("out");
    if (!out) throw cli::UsageError("cave train-prediction needs --out DIR");
    std::vector<std::string> effects = training::predicted_effect_names();
    if (const auto one = args.value("effect")) {
        try {
            (void)training::predicted_effect(*one);
        } catch (const std::invalid_argument& e) {
            throw cli::UsageError(std::string("--effect: ") + e.what());
        }
        effects = {*one};
    }
    Json written = Json::array();
    for (const std::string& name : effects) {
        const training::PredictedEffect effect = training::predicted_effect(name);
        const auto start = std::chrono::steady_clock::now();
        const auto tracks = training::training_tracks(effect);
        const predict::TrajectoryModel model = predict::TrajectoryModel::train(tracks, training::model_config(effect));
        const auto dir = std::filesystem::path(*out) / name;
        model.save(dir);
        written.push_back({{"effect", name},
                           {"dir", dir.string()},
                           {"tracks", tracks.size()},
                           {"support_vectors", model.support_vectors()},
                           {"seconds", ms_since(start) / 1000.0}});
        if (!args.flag("json"))
            std::cout << dir.string() << ": " << name << ", " << tracks.size() << " training tracks, " << model.support_vectors()
                      << " support vectors\n";
    }
    if (args.flag("json")) std::cout << written.dump(2) << "\n";
    return 0;
}

int cmd_predict_check(const std::vector<std::string>& argv) {
    const cli::Args args(argv, {{"effect", "model", "json", "svg", "runs", "seed", "fire", "content", "session"}, {"help"}, 0});
    if (args.flag("help")) {
        std::cout << check_usage;
        return 0;
    }
    const auto name = args.value("effect");
    if (!name) throw cli::UsageError("cave predict-check needs --effect stream|flare");
    training::PredictedEffect effect;
    try {
        effect = training::predicted_effect(*name);
    } catch (const std::invalid_argument& e) {
        throw cli::UsageError(std::string("--effect: ") + e.what());
    }
    const int runs = static_cast<int>(args.integer_or("runs", 5, 1, 1000));
    const auto seed = static_cast<std::uint64_t>(args.integer_or("seed", 7, 0, 1LL << 53));
    const std::filesystem::path model_dir = args.value("model") ? std::filesystem::path(*args.value("model")) : default_model_dir(*name);
    if (!std::filesystem::exists(model_dir / "model.json"))
        throw std::runtime_error(model_dir.string() + ": no trained model (cave train-prediction --out " + model_dir.parent_path().string() + ")");
    const auto shared_model = std::make_shared<const predict::TrajectoryModel>(predict::TrajectoryModel::load(model_dir));
    const predict::TrajectoryModel& model = *shared_model;
    if (model.config().samples != effect.physics.samples)
        throw std::runtime_error((model_dir / "model.json").string() + ": samples: the model's tracks are not this effect's (train it again)");
    const predict::BallisticEffect& e = effect.physics;
    const std::size_t matched = model.config().matched, samples = e.samples;
    std::optional<FireSetup> fire;
    if (const auto scenario = args.value("fire")) {
        const training::Scenario sc = training::load_scenario(training::scenario_file(find_content_dir(args.value("content")), *scenario));
        fire.emplace(FireSetup{training::FireField(sc.burnables, sc.fire), vec3(sc.standoff.position.x, 1.0f, sc.standoff.position.y), {}});
        fire->burning = fire->field.burning_bounds();
    }
    double simulated_fire_total = 0, predicted_fire_total = 0;

    Json cases = Json::array();
    double error_sum = 0, simulated_total = 0, predicted_total = 0;
    std::vector<double> energy_simulated, energy_predicted;
    std::printf("%-6s %-5s %8s %9s %13s %13s %12s\n", "event", "force", "speed", "error", "simulated ms", "predicted ms", "matching ms");
    for (const Case& c : test_cases(effect, seed)) {
        // The full simulation, step by step as a session runs it, every sample kept; then predicted.
        std::vector<Track> simulated(c.v0.size(), Track(samples)), predicted(c.v0.size(), Track(samples));
        const CaseTimes times = time_case(e, model, c, runs, simulated, predicted);
        const double error = predict::normalised_track_error(simulated, predicted, matched);
        const double sim = times.simulated_ms, pred = times.predicted_ms, match = times.matching_ms;
        error_sum += error;
        simulated_total += sim;
        predicted_total += pred;
        cases.push_back({{"event", c.event},
                         {"force", c.force + 1},
                         {"speed_m_s", c.speed},
                         {"error", error},
                         {"simulated_ms", sim},
                         {"predicted_ms", pred},
                         {"matching_ms", match}});
        if (fire) {
            const auto [with_fire_simulated, with_fire_predicted] = time_case_with_fire(e, model, c, runs, *fire);
            cases.back()["simulated_fire_ms"] = with_fire_simulated;
            cases.back()["predicted_fire_ms"] = with_fire_predicted;
            simulated_fire_total += with_fire_simulated;
            predicted_fire_total += with_fire_predicted;
        }
        std::printf("%-6d %-5d %6.2f m/s %9.4f %13.3f %13.3f %12.3f\n", c.event, c.force + 1, static_cast<double>(c.speed), error, sim, pred, match);
        if (c.event == 0 && c.force == 2) energy_simulated = energy(simulated, e), energy_predicted = energy(predicted, e);
    }
    const double mean_error = error_sum / static_cast<double>(cases.size());
    const double ratio = simulated_total > 0 ? predicted_total / simulated_total : 0.0;
    std::printf("%s: mean normalised track error %.4f (the paper's worst: 0.036); predicted / simulated CPU time %.2f (median of %d runs)\n",
                name->c_str(), mean_error, ratio, runs);
    Json j{{"effect", *name},
           {"model", model_dir.string()},
           {"cases", cases},
           {"mean_error", mean_error},
           {"simulated_ms", simulated_total},
           {"predicted_ms", predicted_total},
           {"ratio", ratio},
           {"runs", runs},
           {"particles_per_case", 100},
           {"samples", samples},
           {"matched", matched}};
    if (fire) {
        j["fire"] = *args.value("fire");
        j["simulated_fire_ms"] = simulated_fire_total;
        j["predicted_fire_ms"] = predicted_fire_total;
        j["ratio_fire"] = simulated_fire_total > 0 ? predicted_fire_total / simulated_fire_total : 0.0;
        std::printf("with the %s fire field's queries: simulated %.3f ms, predicted %.3f ms: ratio %.2f\n", args.value("fire")->c_str(),
                    simulated_fire_total, predicted_fire_total, j["ratio_fire"].get<double>());
    }
    if (const auto scenario = args.value("session"))
        j["session"] = time_in_session(*name, shared_model, training::scenario_file(find_content_dir(args.value("content")), *scenario),
                                       test_cases(effect, seed), runs);
    std::optional<std::string> svg = args.value("svg");
    if (const auto json = args.value("json")) {
        std::ofstream(*json) << j.dump(2) << "\n";
        if (!svg) svg = std::filesystem::path(*json).replace_extension(".svg").string();
    }
    if (svg) write_energy_svg(*svg, *name, e, energy_simulated, energy_predicted);
    return 0;
}

}  // namespace cave
