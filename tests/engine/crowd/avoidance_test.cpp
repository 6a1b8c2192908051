// Local avoidance (ORCA) and walking: no overlaps in a crossing, nobody stuck at a door,
// walls never crossed, agents added and removed while the crowd runs.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cstdio>
#include <map>
#include <span>

#include "cave/crowd/nearest_neighbours.hpp"
#include "cave/crowd/orca.hpp"
#include "crowd_test_support.hpp"

namespace cave {
namespace {

// The largest overlap between two agents, as a fraction of the smaller radius: the
// walking radius (radii()) or the speed-dependent personal radius the last step used
// (personal_radii(): the walking radius at the free speed, less when slow).
float worst_overlap(const CrowdSystem& crowd, std::span<const float> radii) {
    SpatialGrid grid;
    grid.build(crowd.positions(), 1.0f);
    float worst = 0.0f;
    for (std::size_t i = 0; i < crowd.size(); ++i) {
        if (!crowd.active(i)) continue;
        grid.for_each_within(crowd.positions()[i], 1.0f, [&](std::uint32_t j) {
            if (j <= i || !crowd.active(j)) return;
            const float d = glm::length(crowd.positions()[j] - crowd.positions()[i]);
            const float overlap = radii[i] + radii[j] - d;
            worst = std::max(worst, overlap / std::min(radii[i], radii[j]));
        });
    }
    return worst;
}

TEST(Orca, HalfPlanesKeepTwoApproachingAgentsApart) {
    // Head-on at 1.34 m/s each, 4 m apart: the solved velocities must not collide within the horizon.
    orca::Problem a;
    a.add_neighbour({0, 0}, {1.34f, 0}, 0.25f, {4, 0}, {-1.34f, 0}, 0.25f, 2.0f, 1.0f / 60.0f);
    const vec2 va = a.solve({1.34f, 0}, 1.5f);
    orca::Problem b;
    b.add_neighbour({4, 0}, {-1.34f, 0}, 0.25f, {0, 0}, {1.34f, 0}, 0.25f, 2.0f, 1.0f / 60.0f);
    const vec2 vb = b.solve({-1.34f, 0}, 1.5f);
    // Closest approach of the two straight lines within 2 s.
    float closest = 1e9f;
    for (float t = 0; t <= 2.0f; t += 0.01f) closest = std::min(closest, glm::length((vec2{4, 0} + vb * t) - (vec2{0, 0} + va * t)));
    EXPECT_GE(closest, 0.5f - 1e-3f);
    EXPECT_LE(glm::length(va), 1.5f + 1e-4f);
    // Nothing in the way: the preferred velocity itself.
    orca::Problem free;
    free.add_neighbour({0, 0}, {1, 0}, 0.25f, {0, 10}, {1, 0}, 0.25f, 2.0f, 0.1f);
    const vec2 v = free.solve({1, 0}, 1.5f);
    EXPECT_NEAR(v.x, 1.0f, 1e-5f);
    EXPECT_NEAR(v.y, 0.0f, 1e-5f);
}

// The half-planes add_neighbours computes four at a time are add_neighbour's, bit for bit,
// in every case: apart (the truncating circle, either leg), overlapping, and overlapping
// with nothing to go by (no plane), with neighbour counts that fill and do not fill the
// last four.
TEST(Orca, BatchedNeighboursGiveTheScalarHalfPlanesBitForBit) {
    Pcg32 rng = Pcg32::from_seed(21);
    const auto u = [&](double lo, double hi) { return static_cast<float>(rng.uniform(lo, hi)); };
    std::size_t compared = 0, overlapping = 0, skipped = 0;
    for (int trial = 0; trial < 2000; ++trial) {
        const vec2 p{u(-5, 5), u(-5, 5)}, v{u(-1.5, 1.5), u(-1.5, 1.5)};
        const float radius = u(0.1, 0.3);
        const std::size_t n = static_cast<std::size_t>(trial % 33);  // 0 .. 32
        orca::Problem one, batched;
        orca::Others others;
        for (std::size_t k = 0; k < n; ++k) {
            // Mostly a few metres away, some touching or overlapping, some exactly on top
            // of the agent with its velocity (no direction to leave by).
            vec2 q{p.x + u(-3, 3), p.y + u(-3, 3)}, w{u(-1.5, 1.5), u(-1.5, 1.5)};
            if (k % 5 == 1) q = p + vec2{u(-0.3, 0.3), u(-0.3, 0.3)};
            if (k % 11 == 3) {
                q = p;
                w = v;
            }
            const float r = u(0.1, 0.3);
            one.add_neighbour(p, v, radius, q, w, r, 2.0f, 1.0f / 60.0f);
            others.add(q, w, r);
            overlapping += glm::length(q - p) <= radius + r;
        }
        batched.add_neighbours(p, v, radius, others, 2.0f, 1.0f / 60.0f);
        ASSERT_EQ(batched.size(), one.size()) << "trial " << trial;
        skipped += n - one.size();
        for (std::size_t h = 0; h < one.size(); ++h) {
            EXPECT_EQ(std::bit_cast<std::uint32_t>(batched[h].point.x), std::bit_cast<std::uint32_t>(one[h].point.x)) << trial << "/" << h;
            EXPECT_EQ(std::bit_cast<std::uint32_t>(batched[h].point.y), std::bit_cast<std::uint32_t>(one[h].point.y)) << trial << "/" << h;
            EXPECT_EQ(std::bit_cast<std::uint32_t>(batched[h].direction.x), std::bit_cast<std::uint32_t>(one[h].direction.x)) << trial << "/" << h;
            EXPECT_EQ(std::bit_cast<std::uint32_t>(batched[h].direction.y), std::bit_cast<std::uint32_t>(one[h].direction.y)) << trial << "/" << h;
            ++compared;
        }
    }
    EXPECT_GT(compared, 20000u);
    EXPECT_GT(overlapping, 2000u);
    EXPECT_GT(skipped, 500u);
}

// The k nearest by distance then rank, as a full sort finds them: with ties, with fewer
// candidates than k, and with more than the selector holds at once (a jammed crowd).
TEST(NearestNeighbours, TheKNearestByDistanceThenRankAsAFullSortFindsThem) {
    Pcg32 rng = Pcg32::from_seed(5);
    for (int trial = 0; trial < 600; ++trial) {
        const std::size_t keep = static_cast<std::size_t>(trial % 34);  // 0 .. 33 (more than max_keep: capped)
        const std::size_t points = trial % 7 == 0 ? 900 : static_cast<std::size_t>(rng.bounded(60));
        std::vector<vec2> at(points);
        // On a coarse lattice, so that equal distances (ties broken by rank) are common.
        for (vec2& q : at) q = vec2{static_cast<float>(rng.bounded(13)) * 0.5f - 3.0f, static_cast<float>(rng.bounded(13)) * 0.5f - 3.0f};
        const vec2 centre{0.0f, 0.0f};
        const float r2 = 2.5f * 2.5f;
        const auto self = static_cast<std::uint32_t>(points / 2);
        NearestNeighbours selector(keep);
        // Offered in runs, as a grid query does.
        for (std::uint32_t first = 0; first < points; first += 37)
            selector.offer_run(at, first, std::min<std::uint32_t>(first + 37, static_cast<std::uint32_t>(points)), centre, r2, self);
        std::array<std::uint32_t, NearestNeighbours::max_keep> got{};
        const std::size_t count = selector.finish(got.data());

        std::vector<std::pair<float, std::uint32_t>> all;
        for (std::uint32_t k = 0; k < points; ++k) {
            const vec2 d = at[k] - centre;
            const float d2 = d.x * d.x + d.y * d.y;
            if (k != self && d2 <= r2) all.emplace_back(d2, k);
        }
        std::sort(all.begin(), all.end());
        const std::size_t expected = std::min({all.size(), keep, NearestNeighbours::max_keep});
        ASSERT_EQ(count, expected) << "trial " << trial;
        for (std::size_t i = 0; i < count; ++i) EXPECT_EQ(got[i], all[i].second) << "trial " << trial << " place " << i;
    }
}

// Two streams of 500 walkers (1 person/m^2) cross at right angles in the open, each
// walker to a point 45 m ahead where it leaves.
Json crossing() {
    return Json{
        {"duration", 80.0},
        {"step", 1.0 / 60.0},
        {"agents",
         Json::array(
             {{{"count", 500}, {"region", {{"min", {-35, -10}}, {"max", {-10, 10}}}}, {"kind", "walker"}, {"goal_offset", {45, 0}}, {"exit", true}},
              {{"count", 500},
               {"region", {{"min", {-10, -35}}, {"max", {10, -10}}}},
               {"kind", "walker"},
               {"goal_offset", {0, 45}},
               {"exit", true}}})}};
}

TEST(CrowdWalking, ThousandAgentCrossingWithoutOverlap) {
    CrowdScenario sc = load_crowd_scenario(JsonDocument{"crossing.json", crossing()}, 3);
    // Random placement overlaps at the start; the first second lets ORCA separate them.
    for (int k = 0; k < 60; ++k) sc.crowd.step(sc.step);
    float worst = 0.0f, worst_walking = 0.0f;
    JobSystem jobs(2);
    while (sc.crowd.time() < 80.0) {
        sc.crowd.step(sc.step, &jobs);
        worst = std::max(worst, worst_overlap(sc.crowd, sc.crowd.personal_radii()));
        worst_walking = std::max(worst_walking, worst_overlap(sc.crowd, sc.crowd.radii()));
    }
    std::size_t arrived = 0;
    for (std::size_t i = 0; i < sc.crowd.size(); ++i) arrived += sc.crowd.arrived(i) ? 1u : 0u;
    std::printf(
        "crossing: worst overlap %.1f %% of the personal radius (%.1f %% of the walking radius: slow agents pack closer), %zu of %zu arrived in 80 "
        "s\n",
        100.0 * static_cast<double>(worst), 100.0 * static_cast<double>(worst_walking), arrived, sc.crowd.size());
    EXPECT_LE(worst, 0.05f);
    EXPECT_EQ(arrived, sc.crowd.size());
}

// A 10 m x 10 m room whose only way out is a door of `width` m in its right wall, a
// portal in the waypoint graph; the walkers leave through it to a node 5 m outside.
Json room_with_door(int agents, float width) {
    const float h = width / 2;
    return Json{
        {"duration", 600.0},
        {"step", 1.0 / 60.0},
        {"stop_when_evacuated", true},
        {"walls", {{{0, 0}, {10, 0}}, {{0, 10}, {10, 10}}, {{0, 0}, {0, 10}}, {{10, 0}, {10, 5 - h}}, {{10, 5 + h}, {10, 10}}}},
        {"doors", {{{"name", "door"}, {"a", {10, 5 - h}}, {"b", {10, 5 + h}}}}},
        {"waypoints", {{"nodes", {{5, 5}, {{"portal", {{10, 5 - h}, {10, 5 + h}}}}, {15, 5}}}, {"edges", {{0, 1}, {1, 2}}}, {"destinations", {2}}}},
        {"agents", {{{"count", agents}, {"region", {{"min", {0.5, 0.5}}, {"max", {8.5, 9.5}}}}, {"kind", "walker"}, {"exit", true}}}}};
}

struct Evacuation {
    std::size_t out = 0, agents = 0, wall_crossings = 0;
    double longest_standing = 0.0;  // the longest time anyone moved less than 0.1 m (stuck)
    double longest_without_progress = 0.0;  // ... less than 0.5 m (queueing at the back counts)
    double longest_without_closing_in = 0.0;  // ... got no 0.1 m closer to the door than it had been (jostled)
    double door_flow = 0.0;  // persons / (m s) in the steady state: from the 10th to the 90th crossing
};

// The longest time since an agent last moved `distance` from where it was then.
struct Stillness {
    float distance;
    std::vector<vec2> anchor;
    std::vector<double> since;
    double longest = 0.0;
    void update(std::size_t i, vec2 p, double t) {
        if (glm::length(p - anchor[i]) > distance) {
            anchor[i] = p;
            since[i] = t;
        }
        longest = std::max(longest, t - since[i]);
    }
};

Evacuation evacuate(float door_width, std::uint64_t seed) {
    CrowdScenario sc = load_crowd_scenario(JsonDocument{"door.json", room_with_door(100, door_width)}, seed);
    Evacuation ev;
    ev.agents = sc.crowd.size();
    const std::vector<vec2> start(sc.crowd.positions().begin(), sc.crowd.positions().end());
    Stillness standing{0.1f, start, std::vector<double>(ev.agents, 0.0)};
    Stillness queueing{0.5f, start, std::vector<double>(ev.agents, 0.0)};
    const vec2 door{10.0f, 5.0f};
    std::vector<float> closest(ev.agents);
    for (std::size_t i = 0; i < ev.agents; ++i) closest[i] = glm::length(start[i] - door);
    std::vector<double> closed_in(ev.agents, 0.0);
    std::vector<double> crossing_times;
    std::vector<vec2> before;
    std::vector<std::uint8_t> was_active(ev.agents);
    while (sc.crowd.time() < 600.0) {
        before.assign(sc.crowd.positions().begin(), sc.crowd.positions().end());
        for (std::size_t i = 0; i < ev.agents; ++i) was_active[i] = sc.crowd.active(i) ? 1 : 0;
        sc.crowd.step(sc.step);
        const double t = sc.crowd.time();
        bool anyone = false;
        for (std::size_t i = 0; i < ev.agents; ++i) {
            if (!was_active[i]) continue;
            const vec2 p = sc.crowd.positions()[i];
            if (before[i].x < 10.0f && p.x >= 10.0f) {
                if (std::fabs(p.y - 5.0f) > door_width / 2) ++ev.wall_crossings;  // out through a wall?
                crossing_times.push_back(t);
            }
            if (!sc.crowd.active(i)) continue;
            anyone = true;
            standing.update(i, p, t);
            queueing.update(i, p, t);
            if (p.x >= 10.0f || glm::length(p - door) < closest[i] - 0.1f) {
                closest[i] = glm::length(p - door);
                closed_in[i] = t;
            }
            ev.longest_without_closing_in = std::max(ev.longest_without_closing_in, t - closed_in[i]);
        }
        if (!anyone) break;
    }
    for (std::size_t i = 0; i < ev.agents; ++i) ev.out += sc.crowd.active(i) ? 0u : 1u;
    ev.longest_standing = standing.longest;
    ev.longest_without_progress = queueing.longest;
    // The first people out walk through an empty door and the last ones arrive one by one:
    // like the bottleneck experiments, count the steady state between them.
    if (crossing_times.size() >= 10) {
        const std::size_t from = crossing_times.size() / 10, to = crossing_times.size() - 1 - crossing_times.size() / 10;
        ev.door_flow = static_cast<double>(to - from) / (static_cast<double>(door_width) * (crossing_times[to] - crossing_times[from]));
    }
    return ev;
}

// 100 walkers leave a 10 m x 10 m room through one door of 0.8 to 2.0 m: everyone gets out,
// nobody through a wall, nobody stands stuck, and the specific flow is in the published
// range (1.3-1.9 persons/(m s), e.g. Seyfried et al. 2009's and Kretz et al. 2006's
// bottleneck experiments) at every width, so the flow grows about linearly with the width.
//
// "Stuck" is standing: moving less than 0.1 m (a shuffle) for 10 s. The time without 0.5 m
// of progress is printed too but not bounded: at the back of a queue of ~100 it is what the
// flow allows (the queue's edge recedes at J / (density x pi x radius), ~0.03 m/s), and so
// is the time without closing in on the door (people jostled aside in the press; docs/crowd.md).
TEST(CrowdWalking, BottleneckEveryoneOutAtPublishedFlow) {
    const std::vector<float> widths{0.8f, 1.0f, 1.2f, 1.6f, 2.0f};
    std::vector<double> per_second;
    for (float width : widths) {
        std::vector<double> flows;
        double standing = 0, progress = 0, closing = 0;
        for (std::uint64_t seed = 1; seed <= 4; ++seed) {
            const Evacuation ev = evacuate(width, seed);
            EXPECT_EQ(ev.out, ev.agents) << "width " << width << " seed " << seed;
            EXPECT_EQ(ev.wall_crossings, 0u);
            EXPECT_LT(ev.longest_standing, 10.0) << "width " << width << " seed " << seed;
            flows.push_back(ev.door_flow);
            standing = std::max(standing, ev.longest_standing);
            progress = std::max(progress, ev.longest_without_progress);
            closing = std::max(closing, ev.longest_without_closing_in);
        }
        const double flow = test::mean(flows);
        std::printf(
            "door %.1f m: specific flow %.2f persons/(m s) (mean of 4 seeds), %.2f persons/s; longest standing (< 0.1 m) %.1f s, "
            "without 0.5 m progress %.1f s, without closing in on the door %.1f s\n",
            static_cast<double>(width), flow, flow * static_cast<double>(width), standing, progress, closing);
        EXPECT_GE(flow, 1.3) << "width " << width;
        EXPECT_LE(flow, 1.9) << "width " << width;
        per_second.push_back(flow * static_cast<double>(width));
    }
    // About linear: a least-squares line through the persons/s explains them within 10 %.
    const double n = static_cast<double>(widths.size());
    double sw = 0, sj = 0, sww = 0, swj = 0;
    for (std::size_t k = 0; k < widths.size(); ++k) {
        const double w = static_cast<double>(widths[k]);
        sw += w, sj += per_second[k], sww += w * w, swj += w * per_second[k];
    }
    const double slope = (n * swj - sw * sj) / (n * sww - sw * sw), intercept = (sj - slope * sw) / n;
    std::printf("persons/s = %.2f + %.2f x width\n", intercept, slope);
    EXPECT_GT(slope, 1.0);
    for (std::size_t k = 0; k < widths.size(); ++k)
        EXPECT_NEAR(per_second[k], intercept + slope * static_cast<double>(widths[k]), 0.1 * per_second[k]) << "width " << widths[k];
}

// RiMEA test 1: one person walks a 40 m x 2 m corridor at 1.34 m/s: 26-34 s.
TEST(CrowdWalking, RimeaTestOneCorridor) {
    const Json corridor{{"duration", 60.0},
                        {"step", 1.0 / 60.0},
                        {"stop_when_evacuated", true},
                        {"walls", {{{0, 0}, {40, 0}}, {{0, 2}, {40, 2}}}},
                        {"agents", {{{"position", {0.3, 1}}, {"kind", "walker"}, {"goal", {40.3, 1}}, {"exit", true}}}}};
    CrowdScenario sc = load_crowd_scenario(JsonDocument{"rimea1.json", corridor}, 1);
    double crossed = 0;
    while (sc.crowd.time() < 60.0 && sc.crowd.active(0)) {
        sc.crowd.step(sc.step);
        if (crossed == 0 && sc.crowd.positions()[0].x >= 40.3f - 0.01f) crossed = sc.crowd.time();
    }
    if (crossed == 0) crossed = sc.crowd.time();
    std::printf("RiMEA 1: 40 m in %.2f s\n", crossed);
    EXPECT_GE(crossed, 26.0);
    EXPECT_LE(crossed, 34.0);
}

// Speed against density (Weidmann 1993: 1.30 / 1.06 / 0.61 / 0.33 m/s at 0.5 / 1 / 2 / 3
// persons/m^2), one-way flow in an 80 m x 4 m corridor, speed measured in a 10 m window in
// the middle from 5 s to 20 s, on the defaults (the headway rule is what makes speed fall).
TEST(CrowdWalking, SpeedVersusDensityFollowsWeidmann) {
    const std::array<std::pair<double, double>, 4> weidmann{{{0.5, 1.30}, {1.0, 1.06}, {2.0, 0.61}, {3.0, 0.33}}};
    for (const auto& [density, expected] : weidmann) {
        const int n = static_cast<int>(density * 80 * 4);
        const Json corridor{
            {"duration", 20.0},
            {"step", 1.0 / 60.0},
            {"walls", {{{-10, 0}, {200, 0}}, {{-10, 4}, {200, 4}}}},
            {"agents", {{{"count", n}, {"region", {{"min", {0, 0.3}}, {"max", {80, 3.7}}}}, {"kind", "walker"}, {"goal_offset", {150, 0}}}}}};
        CrowdScenario sc = load_crowd_scenario(JsonDocument{"weidmann.json", corridor}, 1);
        double sum = 0;
        long samples = 0;
        JobSystem jobs(2);
        while (sc.crowd.time() < 20.0) {
            sc.crowd.step(sc.step, &jobs);
            if (sc.crowd.time() < 5.0) continue;
            for (std::size_t i = 0; i < sc.crowd.size(); ++i) {
                const vec2 p = sc.crowd.positions()[i];
                if (p.x > 40.0f && p.x < 50.0f) {
                    sum += static_cast<double>(sc.crowd.velocities()[i].x);
                    ++samples;
                }
            }
        }
        const double speed = sum / static_cast<double>(samples);
        std::printf("density %.1f /m^2: %.2f m/s (Weidmann %.2f)\n", density, speed, expected);
        EXPECT_NEAR(speed, expected, 0.2 * expected) << "density " << density;
    }
}

// Four friends of different walking speeds (1.0 to 1.6 m/s) walk 40 m: as a group they stay
// together; as strangers they spread out.
TEST(CrowdWalking, GroupsKeepTogether) {
    auto spread = [](bool grouped) {
        Json agents = Json::array();
        for (int k = 0; k < 4; ++k) {
            Json a{{"position", {0.0, 0.8 * k}}, {"kind", "walker"}, {"speed", 1.0 + 0.2 * k}, {"goal_offset", {40, 0}}, {"exit", true}};
            if (grouped) a["group"] = 7;
            agents.push_back(a);
        }
        CrowdScenario sc = load_crowd_scenario(JsonDocument{"group.json", Json{{"duration", 40.0}, {"agents", agents}}}, 1);
        float widest = 0.0f;
        while (sc.crowd.time() < 25.0) {
            sc.crowd.step(sc.step);
            float lo = 1e9f, hi = -1e9f;
            for (std::size_t i = 0; i < sc.crowd.size(); ++i) {
                lo = std::min(lo, sc.crowd.positions()[i].x);
                hi = std::max(hi, sc.crowd.positions()[i].x);
            }
            widest = std::max(widest, hi - lo);
        }
        return widest;
    };
    const float together = spread(true), apart = spread(false);
    std::printf("four walkers over 25 s: spread %.1f m as a group, %.1f m as strangers\n", static_cast<double>(together), static_cast<double>(apart));
    EXPECT_LT(together, 4.0f);  // within the group radius (1.5 m) of the centre, give or take a stride
    EXPECT_GT(apart, 10.0f);
}

TEST(CrowdWalking, AgentsAddedAndRemovedWhileRunning) {
    CrowdScenario sc = load_crowd_scenario(JsonDocument{"crossing.json", crossing()}, 4);
    for (int k = 0; k < 30; ++k) sc.crowd.step(sc.step);
    const std::uint32_t first = sc.crowd.ids()[0];
    ASSERT_TRUE(sc.crowd.remove_agent(first));
    EXPECT_FALSE(sc.crowd.slot_of(first));
    EXPECT_FALSE(sc.crowd.remove_agent(first));
    AgentDesc d;
    d.position = {-20, 0};
    d.kind = AgentKind::walker;
    d.goal = vec2{20, 0};
    const std::uint32_t added = sc.crowd.add_agent(d);
    for (int k = 0; k < 60; ++k) sc.crowd.step(sc.step);
    const auto slot = sc.crowd.slot_of(added);
    ASSERT_TRUE(slot);
    EXPECT_GT(sc.crowd.positions()[*slot].x, -20.0f);  // walking towards its destination
    EXPECT_EQ(sc.crowd.size(), 1000u);
}

TEST(CrowdWalking, SortingAlongTheFloorKeepsEveryAgentAndStaysDeterministic) {
    auto run = [](unsigned threads) {
        CrowdScenario sc = load_crowd_scenario(JsonDocument{"crossing.json", crossing()}, 5);
        JobSystem jobs(threads);
        for (int k = 0; k < 120; ++k) {
            if (k % 30 == 0) {
                // Every agent keeps its state under its id; only slots move.
                std::map<std::uint32_t, std::pair<vec2, float>> before;
                for (std::size_t i = 0; i < sc.crowd.size(); ++i) before[sc.crowd.ids()[i]] = {sc.crowd.positions()[i], sc.crowd.emotions()[i]};
                sc.crowd.sort_spatially();
                EXPECT_EQ(sc.crowd.size(), before.size());
                for (std::size_t i = 0; i < sc.crowd.size(); ++i) {
                    const auto& [p, e] = before.at(sc.crowd.ids()[i]);
                    EXPECT_EQ(sc.crowd.positions()[i], p);
                    EXPECT_EQ(sc.crowd.emotions()[i], e);
                    EXPECT_EQ(sc.crowd.slot_of(sc.crowd.ids()[i]), i);
                }
            }
            sc.crowd.step(sc.step, &jobs);
        }
        return sc.crowd.state_hash();
    };
    EXPECT_EQ(run(1), run(2));
}

}  // namespace
}  // namespace cave
