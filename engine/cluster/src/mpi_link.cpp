#include "cave/cluster/mpi_link.hpp"

#include <mpi.h>

#include <algorithm>
#include <chrono>
#include <thread>
#include <cstdlib>
#include <string>
#include <stdexcept>

namespace cave {

namespace {

MPI_Comm& comm_of(void* p) { return *static_cast<MPI_Comm*>(p); }

// MPI counts are ints: large packets go in pieces of 1 GiB.
constexpr std::size_t piece = std::size_t{1} << 30;

// Waits for a non-blocking collective: polls for `spin_seconds`, then naps between polls.
void wait_for(MPI_Request& request, double spin_seconds) {
    int done = 0;
    const double spin_until = MPI_Wtime() + spin_seconds;
    do {
        MPI_Test(&request, &done, MPI_STATUS_IGNORE);
    } while (!done && MPI_Wtime() < spin_until);
    while (!done) {
        std::this_thread::sleep_for(std::chrono::microseconds(50));
        MPI_Test(&request, &done, MPI_STATUS_IGNORE);
    }
}

void bcast_bytes(std::byte* data, std::size_t bytes, MPI_Comm comm, double spin_seconds) {
    for (std::size_t at = 0; at < bytes; at += piece) {
        const int n = static_cast<int>(std::min(piece, bytes - at));
        MPI_Request request;
        MPI_Ibcast(data + at, n, MPI_BYTE, 0, comm, &request);
        wait_for(request, spin_seconds);
    }
}

unsigned env_unsigned(const char* name) {
    const char* v = std::getenv(name);
    return v ? static_cast<unsigned>(std::strtoul(v, nullptr, 10)) : 0;
}

}  // namespace

bool mpi_job_environment() {
    return std::getenv("OMPI_COMM_WORLD_SIZE") != nullptr || std::getenv("PMI_SIZE") != nullptr || std::getenv("PMIX_RANK") != nullptr;
}

MpiLink::MpiLink() {
    int initialised = 0;
    MPI_Initialized(&initialised);
    if (!initialised) {
        // Only the main thread calls MPI; the job system's workers never do.
        int provided = 0;
        if (MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided) != MPI_SUCCESS) throw std::runtime_error("MPI_Init_thread failed");
    }
    comm_ = new MPI_Comm;
    MPI_Comm_dup(MPI_COMM_WORLD, &comm_of(comm_));
    int r = 0, s = 1;
    MPI_Comm_rank(comm_of(comm_), &r);
    MPI_Comm_size(comm_of(comm_), &s);
    rank_ = static_cast<std::uint32_t>(r);
    size_ = static_cast<std::uint32_t>(s);
    // How to wait (see spin_seconds_): CAVE_CLUSTER_WAIT=spin|nap, else nap when this
    // machine runs more of the job's ranks than it has cores.
    const char* wait = std::getenv("CAVE_CLUSTER_WAIT");
    const unsigned local = std::max({env_unsigned("OMPI_COMM_WORLD_LOCAL_SIZE"), env_unsigned("MPI_LOCALNRANKS"), 1u});
    const bool nap = wait ? std::string(wait) == "nap" : local > std::max(1u, std::thread::hardware_concurrency());
    spin_seconds_ = nap ? 200e-6 : 1e9;
}

MpiLink::~MpiLink() {
    MPI_Comm_free(&comm_of(comm_));
    delete static_cast<MPI_Comm*>(comm_);
    int finalised = 0;
    MPI_Finalized(&finalised);
    if (!finalised) MPI_Finalize();
}

std::string MpiLink::processor_name() const {
    char name[MPI_MAX_PROCESSOR_NAME];
    int length = 0;
    MPI_Get_processor_name(name, &length);
    return std::string(name, static_cast<std::size_t>(length));
}

void MpiLink::broadcast(std::span<const std::byte> bytes) {
    const double start = MPI_Wtime();
    std::uint64_t size = bytes.size();
    MPI_Request request;
    MPI_Ibcast(&size, 1, MPI_UINT64_T, 0, comm_of(comm_), &request);
    wait_for(request, spin_seconds_);
    // MPI_Bcast takes a non-const buffer; the root's is only read.
    bcast_bytes(const_cast<std::byte*>(bytes.data()), bytes.size(), comm_of(comm_), spin_seconds_);
    broadcast_s_.push_back(MPI_Wtime() - start);
}

void MpiLink::receive(std::vector<std::byte>& packet) {
    const double start = MPI_Wtime();
    std::uint64_t size = 0;
    MPI_Request request;
    MPI_Ibcast(&size, 1, MPI_UINT64_T, 0, comm_of(comm_), &request);
    wait_for(request, spin_seconds_);
    packet.resize(size);
    bcast_bytes(packet.data(), packet.size(), comm_of(comm_), spin_seconds_);
    broadcast_s_.push_back(MPI_Wtime() - start);
}

void MpiLink::swap_barrier() {
    const double start = MPI_Wtime();
    MPI_Request request;
    MPI_Ibarrier(comm_of(comm_), &request);
    wait_for(request, spin_seconds_);
    barrier_s_.push_back(MPI_Wtime() - start);
}

std::vector<double> MpiLink::reduce(const std::vector<double>& values, bool min) {
    std::vector<double> out(master() ? values.size() : 0);
    MPI_Reduce(values.data(), master() ? out.data() : nullptr, static_cast<int>(values.size()), MPI_DOUBLE, min ? MPI_MIN : MPI_MAX, 0,
               comm_of(comm_));
    return out;
}
std::vector<double> MpiLink::reduce_min(const std::vector<double>& values) { return reduce(values, true); }
std::vector<double> MpiLink::reduce_max(const std::vector<double>& values) { return reduce(values, false); }

std::vector<std::uint64_t> MpiLink::gather(std::uint64_t value) {
    std::vector<std::uint64_t> out(master() ? size_ : 0);
    MPI_Gather(&value, 1, MPI_UINT64_T, master() ? out.data() : nullptr, 1, MPI_UINT64_T, 0, comm_of(comm_));
    return out;
}

void MpiLink::abort(int code) {
    MPI_Abort(comm_of(comm_), code);
    std::exit(code);  // not reached: MPI_Abort ends the process
}

}  // namespace cave
