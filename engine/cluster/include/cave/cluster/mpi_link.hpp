#pragma once
// Open MPI as the render cluster's transport: the master broadcasts each frame packet, every
// rank waits at the swap barrier before it shows the frame, and the timings of both are kept
// for `cave bench cluster`. One per process, made only for a cluster run (`cave run
// --cluster`): it initialises MPI and finalises it when destroyed.
//
// Failure is MPI's model: MPI_ERRORS_ARE_FATAL, so a rank that dies ends the job (mpirun
// tears it down), and a rank that meets an error calls abort() rather than leave the others
// waiting in a collective. `cave cluster` restarts the job (docs/cluster.md).
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace cave {

// Whether this process was started by mpirun (Open MPI, or a PMI launcher).
bool mpi_job_environment();

class MpiLink {
public:
    MpiLink();
    ~MpiLink();
    MpiLink(const MpiLink&) = delete;
    MpiLink& operator=(const MpiLink&) = delete;

    std::uint32_t rank() const { return rank_; }
    std::uint32_t size() const { return size_; }
    bool master() const { return rank_ == 0; }
    std::string processor_name() const;
    bool naps() const { return spin_seconds_ < 1.0; }  // the wait policy in use

    // Collective. The master sends `bytes` to every rank; the others receive into `packet`.
    void broadcast(std::span<const std::byte> bytes);
    void receive(std::vector<std::byte>& packet);
    // Collective: returns when every rank has reached it (the frame may be shown).
    void swap_barrier();

    // Seconds this rank spent in each broadcast (sending or waiting for the packet) and in
    // each swap barrier, one entry per call.
    const std::vector<double>& broadcast_seconds() const { return broadcast_s_; }
    const std::vector<double>& barrier_seconds() const { return barrier_s_; }

    // Collective: the element-wise minimum (or maximum) of `values` over all ranks, at the
    // master (empty elsewhere). Every rank passes as many values.
    std::vector<double> reduce_min(const std::vector<double>& values);
    std::vector<double> reduce_max(const std::vector<double>& values);
    // Collective: every rank's `value`, at the master (empty elsewhere).
    std::vector<std::uint64_t> gather(std::uint64_t value);

    // Ends the whole job (every rank) with `code`: for an error on one rank.
    [[noreturn]] void abort(int code);

private:
    std::vector<double> reduce(const std::vector<double>& values, bool min);

    std::uint32_t rank_ = 0, size_ = 1;
    // A rank that waits in a collective polls MPI: for ever on a machine of its own (MPI's
    // latency, and nobody else needs the core), for 0.2 ms and then with 50 us naps between
    // polls when the machine runs more ranks than it has cores -- there the spinning would
    // take the cores the renderers and the simulation need (what Open MPI's own
    // mpi_yield_when_idle is for). CAVE_CLUSTER_WAIT=spin|nap overrides.
    double spin_seconds_ = 1e9;
    void* comm_ = nullptr;  // MPI_Comm: the job's world, duplicated (our collectives only)
    std::vector<double> broadcast_s_, barrier_s_;
};

}  // namespace cave
