#include "cave/core/job_system.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <numeric>
#include <set>
#include <stdexcept>
#include <thread>
#include <vector>

namespace cave {

class JobSystemThreads : public ::testing::TestWithParam<unsigned> {};

TEST_P(JobSystemThreads, EveryIndexExactlyOnce) {
    JobSystem jobs(GetParam());
    EXPECT_EQ(jobs.thread_count(), GetParam());
    for (std::size_t grain : {1u, 7u, 64u, 1000u, 5000u}) {
        std::vector<std::atomic<int>> hits(4321);
        jobs.parallel_for(0, hits.size(), grain, [&](std::size_t b, std::size_t e) {
            ASSERT_LE(e - b, grain);
            for (std::size_t i = b; i < e; ++i) hits[i].fetch_add(1);
        });
        for (std::size_t i = 0; i < hits.size(); ++i) ASSERT_EQ(hits[i].load(), 1) << "index " << i << " grain " << grain;
    }
}

TEST_P(JobSystemThreads, OffsetRangesAndEmptyRanges) {
    JobSystem jobs(GetParam());
    std::atomic<long> sum{0};
    jobs.parallel_for(100, 200, 3, [&](std::size_t b, std::size_t e) {
        for (std::size_t i = b; i < e; ++i) sum += static_cast<long>(i);
    });
    EXPECT_EQ(sum.load(), (100 + 199) * 100 / 2);
    bool called = false;
    jobs.parallel_for(5, 5, 1, [&](std::size_t, std::size_t) { called = true; });
    jobs.parallel_for(9, 2, 1, [&](std::size_t, std::size_t) { called = true; });
    EXPECT_FALSE(called);
}

TEST_P(JobSystemThreads, ManyBackToBackCalls) {
    JobSystem jobs(GetParam());
    std::atomic<long> total{0};
    for (int round = 0; round < 2000; ++round) {
        jobs.parallel_for(0, 64, 4, [&](std::size_t b, std::size_t e) { total += static_cast<long>(e - b); });
    }
    EXPECT_EQ(total.load(), 2000 * 64);
}

TEST_P(JobSystemThreads, NestedCallsRunInline) {
    JobSystem jobs(GetParam());
    std::atomic<int> inner{0};
    jobs.parallel_for(0, 8, 1, [&](std::size_t, std::size_t) {
        jobs.parallel_for(0, 10, 1, [&](std::size_t b, std::size_t e) { inner += static_cast<int>(e - b); });
    });
    EXPECT_EQ(inner.load(), 80);
}

TEST_P(JobSystemThreads, ExceptionReachesTheCaller) {
    JobSystem jobs(GetParam());
    EXPECT_THROW(jobs.parallel_for(0, 100, 1,
                                   [&](std::size_t b, std::size_t) {
                                       if (b == 37) throw std::runtime_error("chunk 37");
                                   }),
                 std::runtime_error);
    // The pool is still usable afterwards.
    std::atomic<int> n{0};
    jobs.parallel_for(0, 100, 1, [&](std::size_t b, std::size_t e) { n += static_cast<int>(e - b); });
    EXPECT_EQ(n.load(), 100);
}

TEST_P(JobSystemThreads, ResultsIndependentOfThreadCount) {
    // Per-index work written to per-index slots: the pattern systems use to stay deterministic.
    JobSystem jobs(GetParam());
    std::vector<double> out(10000);
    jobs.parallel_for(0, out.size(), 128, [&](std::size_t b, std::size_t e) {
        for (std::size_t i = b; i < e; ++i) out[i] = static_cast<double>(i) * 0.5 + 1.0;
    });
    double sum = std::accumulate(out.begin(), out.end(), 0.0);
    EXPECT_DOUBLE_EQ(sum, 0.5 * (9999.0 * 10000.0 / 2) + 10000.0);
}

INSTANTIATE_TEST_SUITE_P(Threads, JobSystemThreads, ::testing::Values(1u, 2u, 4u, 8u));

TEST(JobSystem, UsesSeveralThreadsWhenAvailable) {
    JobSystem jobs(4);
    std::mutex m;
    std::set<std::thread::id> ids;
    std::atomic<int> waiting{0};
    jobs.parallel_for(0, 4, 1, [&](std::size_t, std::size_t) {
        {
            std::lock_guard lock(m);
            ids.insert(std::this_thread::get_id());
        }
        // Hold each chunk briefly so the other threads get to take one.
        ++waiting;
        for (int spin = 0; spin < 200 && waiting.load() < 4; ++spin) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    });
    EXPECT_GE(ids.size(), 2u);
}

TEST(JobSystem, CallsFromSeveralOutsideThreadsAreSerialised) {
    JobSystem jobs(3);
    std::atomic<long> total{0};
    std::vector<std::thread> callers;
    for (int t = 0; t < 3; ++t) {
        callers.emplace_back([&] {
            for (int r = 0; r < 200; ++r) jobs.parallel_for(0, 50, 5, [&](std::size_t b, std::size_t e) { total += static_cast<long>(e - b); });
        });
    }
    for (auto& c : callers) c.join();
    EXPECT_EQ(total.load(), 3 * 200 * 50);
}

}  // namespace cave

TEST(JobSystem, RunTeamGivesEveryThreadOneDistinctIndexAtOnce) {
    for (unsigned threads : {1u, 2u, 4u}) {
        cave::JobSystem jobs(threads);
        std::vector<std::atomic<int>> seen(threads);
        std::atomic<unsigned> arrived{0};
        jobs.run_team([&](unsigned index, unsigned count) {
            ASSERT_EQ(count, threads);
            seen[index].fetch_add(1);
            // All members run at the same time: each waits for the others to arrive.
            arrived.fetch_add(1);
            while (arrived.load() < count) std::this_thread::yield();
        });
        for (auto& s : seen) EXPECT_EQ(s.load(), 1);
        // Nested inside a parallel_for chunk: inline, as a team of one.
        jobs.parallel_for(0, 1, 1, [&](std::size_t, std::size_t) {
            jobs.run_team([&](unsigned index, unsigned count) {
                EXPECT_EQ(index, 0u);
                EXPECT_EQ(count, 1u);
            });
        });
    }
}

namespace cave {
TEST(JobSystemDefault, LeavesOneCoreToTheRendererAndTheDevices) {
    const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
    EXPECT_EQ(JobSystem::default_thread_count(), cores > 1 ? cores - 1 : 1u);
    JobSystem jobs;
    EXPECT_EQ(jobs.thread_count(), JobSystem::default_thread_count());
}
}  // namespace cave
