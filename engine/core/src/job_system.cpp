#include "cave/core/job_system.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>

namespace cave {

namespace {
// Depth of parallel_for chunks running on this thread: > 0 means a nested call.
thread_local int t_chunk_depth = 0;

// Marks this thread as inside a chunk (or team function) for the scope, exceptions included.
struct ChunkScope {
    ChunkScope() { ++t_chunk_depth; }
    ~ChunkScope() { --t_chunk_depth; }
    ChunkScope(const ChunkScope&) = delete;
    ChunkScope& operator=(const ChunkScope&) = delete;
};

// Waking a sleeping thread costs tens of microseconds (here, in a virtual machine: an
// empty run_team measured 81 us, a futex wake each way). So a worker that finished polls
// for the next job a little before it sleeps, and a caller polls for its workers to finish
// before it sleeps: work that comes in bursts (a frame's systems, a solver's substeps)
// then passes from thread to thread without a wake-up. The polls are bounded and yield
// the core, so a process that needs the core gets it.
constexpr auto spin_before_sleep = std::chrono::microseconds(200);

template <class Done>
void spin_until(Done&& done) {
    const auto until = std::chrono::steady_clock::now() + spin_before_sleep;
    for (unsigned k = 1; !done(); ++k) {
        if (k % 64 == 0) {
            if (std::chrono::steady_clock::now() > until) return;
            std::this_thread::yield();
        }
#if defined(__x86_64__) || defined(__i386__)
        __builtin_ia32_pause();
#endif
    }
}
}  // namespace

struct JobSystem::Batch {
    Batch(std::size_t b, std::size_t g, std::size_t chunks, FunctionRef<void(std::size_t, std::size_t)> f, std::size_t e)
        : begin(b), end(e), grain(g), chunk_count(chunks), fn(f) {}
    std::size_t begin;
    std::size_t end;
    std::size_t grain;
    std::size_t chunk_count;
    FunctionRef<void(std::size_t, std::size_t)> fn;
    std::atomic<std::size_t> next_chunk{0};
    std::atomic<int> workers_inside{0};  // changed under JobSystem::mutex_; polled without it
    std::exception_ptr error;  // guarded by JobSystem::mutex_
};

struct JobSystem::Team {
    Team(FunctionRef<void(unsigned, unsigned)> f, unsigned n) : fn(f), count(n) {}
    FunctionRef<void(unsigned, unsigned)> fn;
    unsigned count;
    std::atomic<unsigned> next_index{1};  // 0 is the caller's
    std::atomic<int> workers_inside{0};  // changed under JobSystem::mutex_; polled without it
    std::exception_ptr error;  // guarded by JobSystem::mutex_
};

JobSystem::JobSystem(unsigned threads) {
    if (threads == 0) threads = default_thread_count();
    workers_.reserve(threads - 1);
    for (unsigned i = 1; i < threads; ++i) workers_.emplace_back([this] { worker_main(); });
}

// One core is left to what runs beside the engine's jobs: the renderer (lavapipe's own
// threads, a GPU driver's), device threads, audio, another process.
unsigned JobSystem::default_thread_count() {
    const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
    return cores > 1 ? cores - 1 : 1;
}

JobSystem::~JobSystem() {
    {
        std::lock_guard lock(mutex_);
        stopping_ = true;
        stopping_flag_ = true;
    }
    work_ready_.notify_all();
    for (auto& worker : workers_) worker.join();
}

void JobSystem::run_chunks(Batch& batch) {
    const ChunkScope scope;
    try {
        for (;;) {
            const std::size_t chunk = batch.next_chunk.fetch_add(1, std::memory_order_relaxed);
            if (chunk >= batch.chunk_count) break;
            const std::size_t first = batch.begin + chunk * batch.grain;
            const std::size_t last = std::min(batch.end, first + batch.grain);
            batch.fn(first, last);
        }
    } catch (...) {
        // Stop handing out chunks and remember the first error for the caller.
        batch.next_chunk.store(batch.chunk_count, std::memory_order_relaxed);
        std::lock_guard lock(mutex_);
        if (!batch.error) batch.error = std::current_exception();
    }
}

void JobSystem::worker_main() {
    unsigned long long seen = 0;
    for (;;) {
        spin_until([&] { return published_.load(std::memory_order_acquire) != seen || stopping_flag_.load(std::memory_order_relaxed); });
        std::unique_lock lock(mutex_);
        work_ready_.wait(lock, [&] { return stopping_ || generation_ != seen; });
        if (stopping_) return;
        seen = generation_;
        if (Team* team = team_) {
            ++team->workers_inside;
            lock.unlock();
            const unsigned index = team->next_index.fetch_add(1, std::memory_order_relaxed);
            try {
                const ChunkScope scope;
                if (index < team->count) team->fn(index, team->count);
            } catch (...) {
                std::lock_guard error_lock(mutex_);
                if (!team->error) team->error = std::current_exception();
            }
            lock.lock();
            if (--team->workers_inside == 0) work_done_.notify_all();
            continue;
        }
        Batch* batch = current_;
        if (batch == nullptr) continue;
        ++batch->workers_inside;
        lock.unlock();
        run_chunks(*batch);
        lock.lock();
        if (--batch->workers_inside == 0) work_done_.notify_all();
    }
}

void JobSystem::parallel_for(std::size_t begin, std::size_t end, std::size_t grain, FunctionRef<void(std::size_t, std::size_t)> fn) {
    if (end <= begin) return;
    grain = std::max<std::size_t>(grain, 1);
    const std::size_t chunks = (end - begin + grain - 1) / grain;
    if (chunks == 1 || workers_.empty() || t_chunk_depth > 0) {
        // Serial, but with the same chunk boundaries as the parallel path, so anything a
        // system derives per chunk is the same whatever the thread count.
        const ChunkScope scope;
        for (std::size_t first = begin; first < end; first += std::min(grain, end - first)) fn(first, std::min(end, first + grain));
        return;
    }

    std::lock_guard submit(submit_mutex_);
    Batch batch(begin, grain, chunks, fn, end);
    {
        std::lock_guard lock(mutex_);
        current_ = &batch;
        published_.store(++generation_, std::memory_order_release);
    }
    work_ready_.notify_all();
    run_chunks(batch);
    std::exception_ptr error;
    spin_until([&] { return batch.workers_inside.load() == 0; });
    {
        std::unique_lock lock(mutex_);
        // Every chunk is claimed now; the ones workers hold finish before they leave.
        work_done_.wait(lock, [&] { return batch.workers_inside == 0; });
        current_ = nullptr;
        error = batch.error;
    }
    if (error) std::rethrow_exception(error);
}

void JobSystem::run_team(FunctionRef<void(unsigned, unsigned)> fn) {
    if (workers_.empty() || t_chunk_depth > 0) {
        const ChunkScope scope;
        fn(0, 1);
        return;
    }
    std::lock_guard submit(submit_mutex_);
    Team team(fn, thread_count());
    {
        std::lock_guard lock(mutex_);
        team_ = &team;
        published_.store(++generation_, std::memory_order_release);
    }
    work_ready_.notify_all();
    std::exception_ptr error;
    try {
        const ChunkScope scope;
        fn(0, team.count);
    } catch (...) {
        error = std::current_exception();
    }
    spin_until([&] { return team.next_index.load() >= team.count && team.workers_inside.load() == 0; });
    {
        std::unique_lock lock(mutex_);
        // Every worker takes an index (each exactly one: a worker runs once per generation).
        work_done_.wait(lock, [&] { return team.next_index.load() >= team.count && team.workers_inside == 0; });
        team_ = nullptr;
        if (!error) error = team.error;
    }
    if (error) std::rethrow_exception(error);
}

}  // namespace cave
