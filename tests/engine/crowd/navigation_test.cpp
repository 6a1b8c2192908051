// A* on the waypoint graph against brute force, and bad graphs.
#include <gtest/gtest.h>

#include <functional>
#include <limits>

#include "cave/core/rng.hpp"
#include "cave/crowd/waypoint_graph.hpp"
#include "crowd_test_support.hpp"

namespace cave {
namespace {

// The cheapest simple path by trying them all (depth-first over every simple path).
float brute_force_cost(const std::vector<vec2>& nodes, const std::vector<std::vector<float>>& cost, std::uint32_t from, std::uint32_t to) {
    float best = std::numeric_limits<float>::infinity();
    std::vector<bool> on_path(nodes.size(), false);
    std::function<void(std::uint32_t, float)> walk = [&](std::uint32_t n, float so_far) {
        if (n == to) {
            best = std::min(best, so_far);
            return;
        }
        on_path[n] = true;
        for (std::uint32_t m = 0; m < nodes.size(); ++m)
            if (!on_path[m] && std::isfinite(cost[n][m])) walk(m, so_far + cost[n][m]);
        on_path[n] = false;
    };
    walk(from, 0.0f);
    return best;
}

TEST(WaypointGraph, AStarIsOptimalOnRandomSmallGraphs) {
    Pcg32 rng = Pcg32::from_seed(5);
    int compared = 0, unreachable = 0;
    for (int trial = 0; trial < 300; ++trial) {
        const std::uint32_t n = 3 + rng.bounded(7);
        WaypointGraph g;
        std::vector<vec2> nodes;
        for (std::uint32_t k = 0; k < n; ++k) {
            nodes.push_back({static_cast<float>(rng.uniform(0, 20)), static_cast<float>(rng.uniform(0, 20))});
            g.add_node(nodes.back());
        }
        std::vector<std::vector<float>> cost(n, std::vector<float>(n, std::numeric_limits<float>::infinity()));
        for (std::uint32_t a = 0; a < n; ++a)
            for (std::uint32_t b = a + 1; b < n; ++b)
                if (rng.uniform_double() < 0.35) {
                    // Some edges cost more than their length (stairs, a crowded corridor).
                    const float c = glm::length(nodes[b] - nodes[a]) * static_cast<float>(rng.uniform(1.0, 2.0));
                    g.add_edge(a, b, c);
                    cost[a][b] = cost[b][a] = c;
                }
        const std::uint32_t from = rng.bounded(n), to = rng.bounded(n);
        const float expected = brute_force_cost(nodes, cost, from, to);
        const auto path = g.find_path(from, to);
        if (!std::isfinite(expected)) {
            EXPECT_TRUE(path.empty());
            ++unreachable;
            continue;
        }
        ASSERT_FALSE(path.empty());
        EXPECT_EQ(path.front(), from);
        EXPECT_EQ(path.back(), to);
        EXPECT_NEAR(g.path_cost(path), expected, 1e-4f * std::max(1.0f, expected)) << "trial " << trial;
        ++compared;
    }
    EXPECT_GT(compared, 150);
    EXPECT_GT(unreachable, 10);
}

TEST(WaypointGraph, ReportsNodesThatReachNoDestination) {
    WaypointGraph g;
    for (int k = 0; k < 5; ++k) g.add_node({static_cast<float>(k), 0.0f});
    g.add_edge(0, 1);
    g.add_edge(1, 2);
    g.add_edge(3, 4);
    g.add_destination(2);
    EXPECT_EQ(g.nodes_without_destination(), (std::vector<WaypointGraph::Node>{3, 4}));
    EXPECT_THROW(g.add_edge(0, 9), NavigationError);
    EXPECT_THROW(g.add_node({std::numeric_limits<float>::quiet_NaN(), 0.0f}), NavigationError);
}

// Bad scenario input: a clear error naming the file and the JSON path, never a crash.
std::string load_error(const Json& scenario) {
    try {
        load_crowd_scenario(JsonDocument{"bad.json", scenario});
    } catch (const ConfigError& e) {
        return e.what();
    }
    return "(no error)";
}

TEST(CrowdScenarioInput, BadInputNamesFileAndField) {
    const Json graph{{"nodes", {{0, 0}, {10, 0}, {20, 0}}}, {"edges", {{0, 1}}}, {"destinations", {2}}};
    // A walker whose only destination is behind a wall and cannot be reached along the graph.
    std::string e = load_error(
        {{"waypoints", graph}, {"walls", {{{15, -5}, {15, 5}}}}, {"agents", {{{"position", {0, 0}}, {"kind", "walker"}}}}});
    EXPECT_NE(e.find("bad.json"), std::string::npos) << e;
    EXPECT_NE(e.find("/agents/0"), std::string::npos) << e;
    EXPECT_NE(e.find("none can be reached from its nearest waypoint 0"), std::string::npos) << e;
    // NaN positions (JSON has no NaN: a null, or a huge number that overflows to inf).
    e = load_error({{"agents", {{{"position", {1e39, 0}}}}}});
    EXPECT_NE(e.find("/agents/0/position"), std::string::npos) << e;
    e = load_error({{"agents", {{{"position", {nullptr, 0}}}}}});
    EXPECT_NE(e.find("/agents/0/position"), std::string::npos) << e;
    // Zero radius, out-of-range susceptibility, unknown key, unknown strategy.
    e = load_error({{"agents", {{{"position", {0, 0}}, {"radius", 0}}}}});
    EXPECT_NE(e.find("/agents/0/radius"), std::string::npos) << e;
    e = load_error({{"agents", {{{"position", {0, 0}}, {"susceptibility", 1.5}}}}});
    EXPECT_NE(e.find("/agents/0/susceptibility"), std::string::npos) << e;
    e = load_error({{"agents", {{{"position", {0, 0}}, {"radiuss", 0.3}}}}});
    EXPECT_NE(e.find("radiuss"), std::string::npos) << e;
    e = load_error({{"emotion", {{"strategy", "viral"}}}, {"agents", Json::array()}});
    EXPECT_NE(e.find("/emotion/strategy"), std::string::npos) << e;
    e = load_error({{"waypoints", {{"nodes", {{0, 0}}}, {"edges", {{0, 3}}}, {"destinations", {0}}}}, {"agents", Json::array()}});
    EXPECT_NE(e.find("/waypoints/edges/0"), std::string::npos) << e;
    // The API itself refuses bad agents with a CrowdError naming the field.
    CrowdSystem crowd;
    AgentDesc d;
    d.radius = 0.0f;
    EXPECT_THROW(crowd.add_agent(d), CrowdError);
    d.radius = 0.25f;
    d.position.x = std::numeric_limits<float>::quiet_NaN();
    EXPECT_THROW(crowd.add_agent(d), CrowdError);
    EXPECT_EQ(crowd.size(), 0u);
    EXPECT_THROW(crowd.step(0.0f), CrowdError);
}

}  // namespace
}  // namespace cave
