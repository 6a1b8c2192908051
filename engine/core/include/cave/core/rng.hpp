#pragma once
// Seeded random numbers that are the same on every platform and compiler.
//
// Generator: PCG32 (O'Neill 2014, "XSH RR" output on a 64-bit LCG), seeded through
// splitmix64. No std::*_distribution is used anywhere in the engine: their algorithms
// are implementation-defined, so the same seed would give different simulations with
// libstdc++ and libc++. Every function below is specified bit-for-bit here.
#include <cstdint>

namespace cave {

// splitmix64 (Steele, Lea, Flood 2014): a good 64-bit mixer, used to expand seeds.
constexpr std::uint64_t splitmix64(std::uint64_t& state) {
    std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

class Pcg32 {
public:
    // The reference pcg32_srandom_r(initstate, initseq): same stream as the PCG paper's code.
    Pcg32(std::uint64_t init_state, std::uint64_t init_sequence);

    // One 64-bit seed, expanded with splitmix64 into state and stream.
    static Pcg32 from_seed(std::uint64_t seed);

    std::uint32_t next_u32();
    std::uint64_t next_u64();  // two draws, high word first

    // Uniform in [0, 1): 24 (float) or 53 (double) random bits, exact in binary.
    float uniform_float();
    double uniform_double();
    // Uniform in [lo, hi).
    double uniform(double lo, double hi) { return lo + (hi - lo) * uniform_double(); }
    // Uniform integer in [0, bound), unbiased (Lemire's multiply-and-reject).
    std::uint32_t bounded(std::uint32_t bound);
    // Uniform integer in [lo, hi] inclusive.
    std::int32_t uniform_int(std::int32_t lo, std::int32_t hi);
    // Standard normal (mean 0, deviation 1) by Marsaglia's polar method, using the
    // engine's own logarithm so results do not depend on the platform's libm.
    double normal();
    double normal(double mean, double deviation) { return mean + deviation * normal(); }

    // A new independent generator (for a subsystem or a parallel chunk), derived
    // deterministically from this one's stream.
    Pcg32 split();

    std::uint64_t state() const { return state_; }
    std::uint64_t increment() const { return inc_; }

private:
    Pcg32() = default;
    std::uint64_t state_ = 0;
    std::uint64_t inc_ = 1;
    bool has_spare_normal_ = false;
    double spare_normal_ = 0.0;
};

// Natural logarithm built only from IEEE-754 basic operations (+ - * /), which are
// correctly rounded everywhere; libm's log is not required to be. Accurate to ~1 ulp
// for normal positive inputs; returns -inf for 0 and NaN for negatives.
double deterministic_log(double x);

}  // namespace cave
