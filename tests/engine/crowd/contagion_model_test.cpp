// The paper's emotion contagion model against its analytic behaviour (many seeds, fixed).
// Label `statistics`: run by ./tools/test, not repeated under the sanitizers (minutes there).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "cave/core/job_system.hpp"
#include "crowd_test_support.hpp"

namespace cave {
namespace {

using test::deviation;
using test::mean;
using test::run_scenario_json;
using test::spatial;
using test::well_mixed;

struct Times {
    std::vector<double> t50, t90;
};

Times run_seeds(const Json& scenario, int seeds, std::uint64_t first_seed = 1) {
    Times t;
    for (int k = 0; k < seeds; ++k) {
        const CrowdRunResult r = run_scenario_json(scenario, first_seed + static_cast<std::uint64_t>(k));
        EXPECT_TRUE(r.t50 && r.t90) << "seed " << first_seed + static_cast<std::uint64_t>(k);
        if (r.t50) t.t50.push_back(*r.t50);
        if (r.t90) t.t90.push_back(*r.t90);
    }
    return t;
}

// Time for the mean-field ODE di/dt = (1 - i) * rate(i) to go from i0 to `target`.
template <class Rate>
double ode_time(double i0, double target, Rate rate) {
    double i = i0, t = 0.0;
    constexpr double h = 1e-4;
    while (i < target) {
        // Runge-Kutta 4 on f(i) = (1 - i) rate(i).
        auto f = [&](double x) { return (1.0 - x) * rate(x); };
        const double k1 = f(i), k2 = f(i + 0.5 * h * k1), k3 = f(i + 0.5 * h * k2), k4 = f(i + h * k3);
        i += h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
        t += h;
    }
    return t;
}

// The issue's numbers: N = 1000, 10 sad, s = 0.5, t = 1 s, exponential lapses ->
// SI logistic with beta = s / t: t50 = ln(99) / 0.5 = 9.19 s, t90 = ln(891) / 0.5 = 13.58 s.
TEST(ContagionModel, StrongWellMixedFollowsTheLogisticModel) {
    const Times t = run_seeds(well_mixed(1000, 10, "strong", "exponential", 1.0 / 60.0, 20.0), 100);
    const double t50 = std::log(99.0) / 0.5, t90 = std::log(0.9 / 0.1 * 99.0) / 0.5;
    EXPECT_NEAR(t50, 9.19, 0.005);
    EXPECT_NEAR(t90, 13.58, 0.005);
    std::printf("well-mixed strong, exponential lapses (100 seeds): t50 %.3f s (SI %.3f), t90 %.3f s (SI %.3f)\n", mean(t.t50), t50, mean(t.t90),
                t90);
    EXPECT_NEAR(mean(t.t50), t50, 0.05 * t50);
    EXPECT_NEAR(mean(t.t90), t90, 0.05 * t90);
}

// Fixed lapses: each susceptible appraises exactly once per t, affected with probability
// s * i, so its hazard is -ln(1 - s * i) / t.
TEST(ContagionModel, StrongWellMixedWithFixedLapsesFollowsItsRate) {
    const Times t = run_seeds(well_mixed(1000, 10, "strong", "fixed", 1.0 / 60.0, 20.0), 100);
    auto rate = [](double i) { return -std::log(1.0 - 0.5 * i) / 1.0; };
    const double t50 = ode_time(0.01, 0.5, rate), t90 = ode_time(0.01, 0.9, rate);
    std::printf("well-mixed strong, fixed lapses (100 seeds): t50 %.3f s (ODE %.3f), t90 %.3f s (ODE %.3f)\n", mean(t.t50), t50, mean(t.t90), t90);
    EXPECT_NEAR(mean(t.t50), t50, 0.05 * t50);
    EXPECT_NEAR(mean(t.t90), t90, 0.05 * t90);
}

// By steps: one observer (s = 0.5) sees only a happy agent that never changes (s = 0).
// From sad, n = 2 steps reach happy.
struct StepTimes {
    std::vector<double> times;
    bool jumped = false;
};

// The source is a calming agent: it never appraises, so every appraisal counted is the
// observer's, and a jump is a change of more than one step per appraisal.
StepTimes time_two_steps(const char* timer, int seeds, std::uint64_t first_seed) {
    StepTimes out;
    const Json scenario{{"duration", 30.0},
                        {"step", 1.0 / 60.0},
                        {"track", "happy"},
                        {"emotion", {{"strategy", "steps"}, {"timer", timer}, {"immunity", 1.0}, {"well_mixed", true}}},
                        {"avoidance", {{"enabled", false}}},
                        {"agents", Json::array({{{"position", {0, 0}}, {"emotion", -1}, {"susceptibility", 0.5}},
                                                {{"position", {1, 0}}, {"emotion", 1}, {"kind", "calming"}}})}};
    for (int k = 0; k < seeds; ++k) {
        CrowdScenario sc = load_crowd_scenario(JsonDocument{"steps.json", scenario}, first_seed + static_cast<std::uint64_t>(k));
        float e = sc.crowd.emotions()[0];
        while (sc.crowd.time() < 60.0) {
            const std::uint64_t appraisals = sc.crowd.appraisals();
            sc.crowd.step(sc.step);
            const float now = sc.crowd.emotions()[0];
            if (std::fabs(now - e) > static_cast<float>(sc.crowd.appraisals() - appraisals)) out.jumped = true;
            e = now;
            if (e == 1.0f) break;
        }
        out.times.push_back(sc.crowd.time());
    }
    return out;
}

TEST(ContagionModel, ByStepsExponentialLapsesTakeNtOverSOnAverage) {
    // Each step needs a geometric number of appraisals (mean 1/s), each an exponential
    // lapse of mean t: the time for n steps is Gamma(n, t/s), mean n t / s, deviation sqrt(n) t / s.
    const StepTimes r = time_two_steps("exponential", 4000, 90001);
    EXPECT_FALSE(r.jumped);
    const double n = 2, t = 1, s = 0.5;
    std::printf("by steps, exponential: mean %.3f s (n t/s %.3f), sd %.3f s (sqrt(n) t/s %.3f)\n", mean(r.times), n * t / s, deviation(r.times),
                std::sqrt(n) * t / s);
    EXPECT_NEAR(mean(r.times), n * t / s, 0.05 * n * t / s);
    EXPECT_NEAR(deviation(r.times), std::sqrt(n) * t / s, 0.07 * std::sqrt(n) * t / s);
}

TEST(ContagionModel, ByStepsFixedLapsesMatchTheIssueFormula) {
    // K appraisals (sum of n geometric(s)): mean n / s, variance n (1 - s) / s^2; the time is
    // K t less the first lapse's uniform phase U(0, t) (clocks start out of step): mean
    // n t / s - t / 2, variance n (1 - s) t^2 / s^2 + t^2 / 12. Without the phase it is the
    // issue's n t / s and sqrt(n (1 - s)) t / s.
    const StepTimes r = time_two_steps("fixed", 4000, 70001);
    EXPECT_FALSE(r.jumped);
    const double n = 2, t = 1, s = 0.5;
    const double expected_mean = n * t / s - t / 2, expected_sd = std::sqrt(n * (1 - s) * t * t / (s * s) + t * t / 12);
    std::printf("by steps, fixed: mean %.3f s (expected %.3f), sd %.3f s (expected %.3f; issue's sqrt(n(1-s)) t/s = %.3f)\n", mean(r.times),
                expected_mean, deviation(r.times), expected_sd, std::sqrt(n * (1 - s)) * t / s);
    EXPECT_NEAR(mean(r.times) + t / 2, n * t / s, 0.05 * n * t / s);
    EXPECT_NEAR(deviation(r.times), expected_sd, 0.07 * expected_sd);
}

TEST(ContagionModel, FrameRateIndependent) {
    // Appraisals are scheduled in simulation time: 30, 60 and 120 Hz sample the same process.
    std::vector<double> means;
    for (double hz : {30.0, 60.0, 120.0}) {
        const Times t = run_seeds(well_mixed(1000, 10, "strong", "exponential", 1.0 / hz, 20.0), 40, 500);
        means.push_back(mean(t.t50));
        std::printf("%3.0f Hz: mean t50 %.3f s over 40 seeds\n", hz, mean(t.t50));
    }
    // Between-seed deviation of t50 is ~0.9 s; the mean of 40 is good to ~0.15 s; a step of
    // 1/30 s quantises t50 by at most 0.033 s.
    EXPECT_NEAR(means[0], means[2], 0.5);
    EXPECT_NEAR(means[1], means[2], 0.5);
}

// The issue's spatial reference: 1,000 static agents in 50 m x 50 m, 5 m view, one sad agent
// at the centre, s = 0.5, t = 1 s (an independent Monte Carlo gives ~22 s at 360 deg, ~24 s at 180 deg).
TEST(ContagionModel, SpatialReferenceT50) {
    double t360 = 0, t180 = 0;
    for (double angle : {360.0, 180.0}) {
        std::vector<double> t50;
        for (std::uint64_t seed = 1; seed <= 20; ++seed) {
            const CrowdRunResult r = run_scenario_json(spatial(angle, 60.0), seed);
            ASSERT_TRUE(r.t50) << "seed " << seed << " angle " << angle;
            t50.push_back(*r.t50);
        }
        std::printf("spatial reference, %3.0f deg view: mean t50 %.2f s (sd %.2f, 20 seeds)\n", angle, mean(t50), deviation(t50));
        (angle == 360.0 ? t360 : t180) = mean(t50);
    }
    EXPECT_NEAR(t360, 22.0, 0.2 * 22.0);
    EXPECT_NEAR(t180, 24.0, 0.2 * 24.0);
    EXPECT_GT(t180, t360);  // half the view, fewer chances to see the sad front coming
}

}  // namespace
}  // namespace cave
