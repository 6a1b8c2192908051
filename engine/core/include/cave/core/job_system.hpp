#pragma once
// A fixed pool of worker threads for data-parallel loops.
//
// parallel_for splits [begin, end) into chunks of `grain` items; the workers and the
// calling thread take chunks until none are left, and the call returns when all are done.
// A call allocates nothing. Calls made from inside a chunk (nested) run inline on the
// calling thread, so systems can use parallel_for without knowing who called them.
// Chunk boundaries depend only on (begin, end, grain), never on the thread count.
// Results must not depend on which thread ran a chunk: that is what keeps simulations
// deterministic whatever the thread count.
#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

#include "cave/core/function_ref.hpp"

namespace cave {

class JobSystem {
public:
    // threads: total threads that work in a parallel_for, the caller included.
    // 0 means default_thread_count(): every core but one.
    static unsigned default_thread_count();
    explicit JobSystem(unsigned threads = 0);
    ~JobSystem();
    JobSystem(const JobSystem&) = delete;
    JobSystem& operator=(const JobSystem&) = delete;

    unsigned thread_count() const { return static_cast<unsigned>(workers_.size()) + 1; }

    // fn(chunk_begin, chunk_end) is called for disjoint chunks covering [begin, end).
    // An exception thrown by fn is rethrown here (the first one; the others are dropped).
    void parallel_for(std::size_t begin, std::size_t end, std::size_t grain, FunctionRef<void(std::size_t, std::size_t)> fn);

    // Runs fn(index, count) once on each of `count` = thread_count() threads at the same
    // time (the caller is index 0), for work that synchronises inside with a barrier (one
    // hand-off for a whole solver iteration instead of one per parallel_for). Nested or
    // single-threaded: fn(0, 1) inline. The result must not depend on which thread got
    // which index.
    void run_team(FunctionRef<void(unsigned, unsigned)> fn);

private:
    struct Batch;
    struct Team;
    void worker_main();
    void run_chunks(Batch& batch);

    std::vector<std::thread> workers_;
    std::mutex submit_mutex_;  // one parallel_for at a time from outside the pool
    std::mutex mutex_;
    std::condition_variable work_ready_;
    std::condition_variable work_done_;
    Batch* current_ = nullptr;
    Team* team_ = nullptr;
    unsigned long long generation_ = 0;
    bool stopping_ = false;
    // generation_ and stopping_ for workers polling before they sleep (written under mutex_).
    std::atomic<unsigned long long> published_{0};
    std::atomic<bool> stopping_flag_{false};
};

}  // namespace cave
