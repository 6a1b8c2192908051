#pragma once
// Helpers for the crowd tests: scenarios are written as JSON and run through the same
// loader and runner `cave crowd-sim` uses.
#include <cmath>
#include <numeric>
#include <string>
#include <vector>

#include "cave/crowd/crowd_scenario.hpp"

namespace cave::test {

inline CrowdRunResult run_scenario_json(const Json& scenario, std::uint64_t seed, JobSystem* jobs = nullptr) {
    CrowdScenario sc = load_crowd_scenario(JsonDocument{"test-scenario.json", scenario}, seed);
    return run_crowd_scenario(sc, jobs);
}

inline double mean(const std::vector<double>& v) { return std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size()); }

inline double deviation(const std::vector<double>& v) {
    const double m = mean(v);
    double s = 0;
    for (double x : v) s += (x - m) * (x - m);
    return std::sqrt(s / static_cast<double>(v.size() - 1));
}

}  // namespace cave::test
