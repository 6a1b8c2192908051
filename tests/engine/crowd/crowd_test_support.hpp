#pragma once
// Helpers for the crowd tests: scenarios are written as JSON and run through the same
// loader and runner `cave crowd-sim` uses.
#include <cmath>
#include <numeric>
#include <string>
#include <vector>

#include "cave/core/config.hpp"
#include "cave/crowd/crowd_scenario.hpp"

namespace cave::test {

inline CrowdRunResult run_scenario_json(const Json& scenario, std::uint64_t seed, JobSystem* jobs = nullptr) {
    CrowdScenario sc = load_crowd_scenario(JsonDocument{"test-scenario.json", scenario}, seed);
    return run_crowd_scenario(sc, jobs);
}

// The ConfigError a scenario's JSON gets from the loader ("no error" when it loads).
inline std::string load_error(const char* file, const Json& scenario) {
    try {
        (void)load_crowd_scenario(JsonDocument{file, scenario}, 1);
    } catch (const ConfigError& e) {
        return e.what();
    }
    return "no error";
}

inline double mean(const std::vector<double>& v) { return std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size()); }

inline double deviation(const std::vector<double>& v) {
    const double m = mean(v);
    double s = 0;
    for (double x : v) s += (x - m) * (x - m);
    return std::sqrt(s / static_cast<double>(v.size() - 1));
}

// N agents, `sad` of them sad, every agent perceives every other (the SI model's mixing).
inline Json well_mixed(int n, int sad, const char* strategy, const char* timer, double step, double duration) {
    return Json{
        {"duration", duration},
        {"step", step},
        {"emotion", {{"strategy", strategy}, {"timer", timer}, {"immunity", 1.0}, {"well_mixed", true}}},
        {"avoidance", {{"enabled", false}}},
        {"agents", Json::array({{{"count", sad}, {"region", {{"min", {0, 0}}, {"max", {10, 10}}}}, {"emotion", -1}, {"susceptibility", 0.5}},
                                {{"count", n - sad}, {"region", {{"min", {0, 0}}, {"max", {10, 10}}}}, {"emotion", 0}, {"susceptibility", 0.5}}})}};
}

// The spatial reference: static agents in 50 m x 50 m, one sad at the centre.
inline Json spatial(double view_angle, double duration) {
    return Json{{"duration", duration},
                {"step", 0.05},
                {"emotion", {{"strategy", "strong"}, {"timer", "exponential"}, {"immunity", 1.0}, {"view_radius", 5.0}, {"view_angle", view_angle}}},
                {"avoidance", {{"enabled", false}}},
                {"agents", Json::array({{{"position", {25, 25}}, {"emotion", -1}, {"susceptibility", 0.5}},
                                        {{"count", 999}, {"region", {{"min", {0, 0}}, {"max", {50, 50}}}}, {"susceptibility", 0.5}}})}};
}

}  // namespace cave::test
