// A* on the waypoint graph against brute force, and bad graphs.
#include <gtest/gtest.h>

#include <array>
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

// A door as a portal: its two jambs, not one point in front of it.
Json room_with_portal(const Json& agents) {
    return Json{{"duration", 30.0},
                {"walls", {{{10, 0}, {10, 4}}, {{10, 6}, {10, 10}}}},
                {"waypoints", {{"nodes", {{5, 5}, {{"portal", {{10, 4}, {10, 6}}}}, {15, 5}}}, {"edges", {{0, 1}, {1, 2}}}, {"destinations", {2}}}},
                {"agents", agents}};
}

TEST(WaypointGraph, PortalsAreDoorsBetweenTwoJambs) {
    WaypointGraph g;
    const auto n = g.add_portal({10, 4}, {10, 6});
    EXPECT_TRUE(g.is_portal(n));
    EXPECT_EQ(g.position(n), vec2(10, 5));
    EXPECT_FALSE(g.is_portal(g.add_node({0, 0})));
    EXPECT_THROW(g.add_portal({1, 1}, {1, 1}), NavigationError);
    EXPECT_THROW(g.add_portal({std::numeric_limits<float>::infinity(), 0.0f}, {1, 1}), NavigationError);
}

TEST(CrowdNavigation, WalkersThroughAPortalUseItsWidthAndNobodyTurnsBack) {
    // Someone pressed against the wall just beside the door steps sideways into the opening
    // (towards its nearer part), never back into the room towards a point in front of it.
    CrowdScenario beside = load_crowd_scenario(JsonDocument{"portal.json", room_with_portal({{{"position", {9.7, 3.6}}, {"kind", "walker"}}})});
    beside.crowd.step(1.0f / 60.0f);
    const vec2 v = beside.crowd.velocities()[0];
    EXPECT_GE(v.x, 0.0f);
    EXPECT_GT(v.y, 0.5f);
    // Walkers coming at the door from above and below go through it where their straight
    // line to the next waypoint crosses it (clamped into the opening), not all at its middle.
    CrowdScenario spread = load_crowd_scenario(JsonDocument{
        "portal.json",
        room_with_portal({{{"position", {7, 9}}, {"kind", "walker"}, {"exit", true}}, {{"position", {7, 1}}, {"kind", "walker"}, {"exit", true}}})});
    std::array<float, 2> crossed_at{0, 0};
    for (int k = 0; k < 600; ++k) {
        const std::vector<vec2> before(spread.crowd.positions().begin(), spread.crowd.positions().end());
        spread.crowd.step(1.0f / 60.0f);
        for (std::size_t i = 0; i < 2; ++i)
            if (before[i].x < 10.0f && spread.crowd.positions()[i].x >= 10.0f) crossed_at[spread.crowd.ids()[i]] = spread.crowd.positions()[i].y;
    }
    EXPECT_GT(crossed_at[0], 5.4f);  // the upper part of the 2 m door
    EXPECT_LT(crossed_at[1], 4.6f);  // the lower part
    EXPECT_LE(crossed_at[0], 6.0f - 0.25f);
    EXPECT_GE(crossed_at[1], 4.0f + 0.25f);
    for (std::size_t i = 0; i < spread.crowd.size(); ++i) EXPECT_TRUE(spread.crowd.arrived(i));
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
    std::string e = load_error({{"waypoints", graph}, {"walls", {{{15, -5}, {15, 5}}}}, {"agents", {{{"position", {0, 0}}, {"kind", "walker"}}}}});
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
    // A portal with one end point, two equal ones, or an unknown key.
    e = load_error({{"waypoints", {{"nodes", {{{"portal", {{0, 0}}}}}}, {"destinations", {0}}}}, {"agents", Json::array()}});
    EXPECT_NE(e.find("/waypoints/nodes/0/portal"), std::string::npos) << e;
    e = load_error({{"waypoints", {{"nodes", {{{"portal", {{1, 2}, {1, 2}}}}}}, {"destinations", {0}}}}, {"agents", Json::array()}});
    EXPECT_NE(e.find("/waypoints/nodes/0/portal"), std::string::npos) << e;
    EXPECT_NE(e.find("two equal end points"), std::string::npos) << e;
    e = load_error({{"waypoints", {{"nodes", {{{"door", {{0, 0}, {1, 0}}}}}}, {"destinations", {0}}}}, {"agents", Json::array()}});
    EXPECT_NE(e.find("door"), std::string::npos) << e;
    e = load_error({{"avoidance", {{"standing_radius", 1.5}}}, {"agents", Json::array()}});
    EXPECT_NE(e.find("/avoidance/standing_radius"), std::string::npos) << e;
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
