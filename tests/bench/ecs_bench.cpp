// ECS benchmarks (Google Benchmark). Reproduce with:
//   build/bin/bench_ecs --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
// Target (issue 2): a two-component view over 1,000,000 entities in <= 3 ms on one core.
#include <benchmark/benchmark.h>

#include <vector>

#include "cave/core/rng.hpp"
#include "cave/ecs/world.hpp"

namespace {

struct Position {
    float x, y, z;
};
struct Velocity {
    float x, y, z;
};

void populate(cave::World& w, std::size_t n) {
    w.pool<Position>().reserve(n);
    w.pool<Velocity>().reserve(n);
    for (std::size_t i = 0; i < n; ++i) {
        const cave::Entity e = w.create();
        w.add<Position>(e, 0.0f, 0.0f, 0.0f);
        w.add<Velocity>(e, 1.0f, 2.0f, 3.0f);
    }
}

// The integration loop every particle/agent system runs.
void BM_ViewTwoComponents(benchmark::State& state) {
    cave::World w;
    const auto n = static_cast<std::size_t>(state.range(0));
    populate(w, n);
    for (auto _ : state) {
        w.view<Position, Velocity>().each([](Position& p, const Velocity& v) {
            p.x += v.x * 0.01f;
            p.y += v.y * 0.01f;
            p.z += v.z * 0.01f;
        });
        benchmark::ClobberMemory();
    }
    state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * state.range(0));
}
BENCHMARK(BM_ViewTwoComponents)->Arg(1000)->Arg(1000000)->Unit(benchmark::kMillisecond);

// Baseline: the same loop over two plain arrays, no entity system at all.
void BM_RawArraysBaseline(benchmark::State& state) {
    const auto n = static_cast<std::size_t>(state.range(0));
    std::vector<Position> positions(n, Position{0, 0, 0});
    std::vector<Velocity> velocities(n, Velocity{1, 2, 3});
    for (auto _ : state) {
        for (std::size_t i = 0; i < n; ++i) {
            positions[i].x += velocities[i].x * 0.01f;
            positions[i].y += velocities[i].y * 0.01f;
            positions[i].z += velocities[i].z * 0.01f;
        }
        benchmark::ClobberMemory();
    }
    state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * state.range(0));
}
BENCHMARK(BM_RawArraysBaseline)->Arg(1000)->Arg(1000000)->Unit(benchmark::kMillisecond);

// The same loop where only every other entity has the second component and the pools
// are in different orders: the view walks the smaller pool and probes the other.
void BM_ViewSparseOverlap(benchmark::State& state) {
    cave::World w;
    const auto n = static_cast<std::size_t>(state.range(0));
    std::vector<cave::Entity> es;
    for (std::size_t i = 0; i < n; ++i) {
        es.push_back(w.create());
        w.add<Position>(es.back(), 0.0f, 0.0f, 0.0f);
    }
    for (std::size_t i = n; i-- > 0;) {
        if (i % 2 == 0) w.add<Velocity>(es[i], 1.0f, 2.0f, 3.0f);
    }
    for (auto _ : state) {
        w.view<Position, Velocity>().each([](Position& p, const Velocity& v) { p.x += v.x; });
        benchmark::ClobberMemory();
    }
    state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * state.range(0) / 2);
}
BENCHMARK(BM_ViewSparseOverlap)->Arg(1000)->Arg(1000000)->Unit(benchmark::kMillisecond);

// Create and destroy entities with two components, recycling slots.
void BM_CreateDestroyChurn(benchmark::State& state) {
    cave::World w;
    const auto n = static_cast<std::size_t>(state.range(0));
    std::vector<cave::Entity> es(n);
    for (auto _ : state) {
        for (auto& e : es) {
            e = w.create();
            w.add<Position>(e, 0.0f, 0.0f, 0.0f);
            w.add<Velocity>(e, 0.0f, 0.0f, 0.0f);
        }
        for (auto e : es) w.destroy(e);
    }
    state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * state.range(0));
}
BENCHMARK(BM_CreateDestroyChurn)->Arg(1000)->Arg(100000)->Unit(benchmark::kMillisecond);

// Add and remove one component on random live entities.
void BM_AddRemoveChurn(benchmark::State& state) {
    cave::World w;
    const auto n = static_cast<std::size_t>(state.range(0));
    std::vector<cave::Entity> es;
    for (std::size_t i = 0; i < n; ++i) {
        es.push_back(w.create());
        w.add<Position>(es.back(), 0.0f, 0.0f, 0.0f);
    }
    cave::Pcg32 rng = cave::Pcg32::from_seed(1);
    std::vector<std::uint32_t> picks(n);
    for (auto& p : picks) p = rng.bounded(static_cast<std::uint32_t>(n));
    for (auto _ : state) {
        for (std::uint32_t p : picks) {
            if (!w.remove<Velocity>(es[p])) w.add<Velocity>(es[p], 0.0f, 0.0f, 0.0f);
        }
    }
    state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * state.range(0));
}
BENCHMARK(BM_AddRemoveChurn)->Arg(1000)->Arg(100000)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
