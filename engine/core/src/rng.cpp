#include "cave/core/rng.hpp"

#include <cmath>
#include <cstring>
#include <limits>

namespace cave {

Pcg32::Pcg32(std::uint64_t init_state, std::uint64_t init_sequence) {
    state_ = 0;
    inc_ = (init_sequence << 1u) | 1u;
    next_u32();
    state_ += init_state;
    next_u32();
}

Pcg32 Pcg32::from_seed(std::uint64_t seed) {
    std::uint64_t s = seed;
    const std::uint64_t state = splitmix64(s);
    const std::uint64_t stream = splitmix64(s);
    return Pcg32(state, stream);
}

std::uint32_t Pcg32::next_u32() {
    const std::uint64_t old = state_;
    state_ = old * 6364136223846793005ull + inc_;
    const auto xorshifted = static_cast<std::uint32_t>(((old >> 18u) ^ old) >> 27u);
    const auto rot = static_cast<std::uint32_t>(old >> 59u);
    return (xorshifted >> rot) | (xorshifted << ((32u - rot) & 31u));
}

std::uint64_t Pcg32::next_u64() {
    const std::uint64_t hi = next_u32();
    return (hi << 32) | next_u32();
}

float Pcg32::uniform_float() { return static_cast<float>(next_u32() >> 8) * (1.0f / 16777216.0f); }

double Pcg32::uniform_double() { return static_cast<double>(next_u64() >> 11) * (1.0 / 9007199254740992.0); }

std::uint32_t Pcg32::bounded(std::uint32_t bound) {
    if (bound == 0) return 0;
    std::uint64_t m = std::uint64_t{next_u32()} * bound;
    auto low = static_cast<std::uint32_t>(m);
    if (low < bound) {
        const std::uint32_t threshold = (0u - bound) % bound;
        while (low < threshold) {
            m = std::uint64_t{next_u32()} * bound;
            low = static_cast<std::uint32_t>(m);
        }
    }
    return static_cast<std::uint32_t>(m >> 32);
}

std::int32_t Pcg32::uniform_int(std::int32_t lo, std::int32_t hi) {
    if (hi < lo) return lo;
    const auto span = static_cast<std::uint64_t>(static_cast<std::int64_t>(hi) - lo) + 1;
    if (span > std::numeric_limits<std::uint32_t>::max()) {
        return static_cast<std::int32_t>(static_cast<std::int64_t>(next_u32()) + std::numeric_limits<std::int32_t>::min());
    }
    return static_cast<std::int32_t>(lo + static_cast<std::int64_t>(bounded(static_cast<std::uint32_t>(span))));
}

double Pcg32::normal() {
    if (has_spare_normal_) {
        has_spare_normal_ = false;
        return spare_normal_;
    }
    double u = 0, v = 0, s = 0;
    do {
        u = 2.0 * uniform_double() - 1.0;
        v = 2.0 * uniform_double() - 1.0;
        s = u * u + v * v;
    } while (s >= 1.0 || s == 0.0);
    // sqrt is correctly rounded by IEEE-754, so std::sqrt is safe here.
    const double factor = std::sqrt(-2.0 * deterministic_log(s) / s);
    spare_normal_ = v * factor;
    has_spare_normal_ = true;
    return u * factor;
}

Pcg32 Pcg32::split() {
    Pcg32 child;
    std::uint64_t s = next_u64();
    const std::uint64_t state = splitmix64(s);
    const std::uint64_t stream = splitmix64(s);
    child = Pcg32(state, stream);
    return child;
}

double deterministic_log(double x) {
    if (std::isnan(x) || x < 0.0) return std::numeric_limits<double>::quiet_NaN();
    if (x == 0.0) return -std::numeric_limits<double>::infinity();
    if (std::isinf(x)) return x;

    // Split x = m * 2^e with m in [sqrt(1/2), sqrt(2)) by reading the IEEE bits
    // (frexp is exact too, but bit access keeps subnormals explicit).
    std::uint64_t bits = 0;
    std::memcpy(&bits, &x, sizeof bits);
    int exponent = static_cast<int>((bits >> 52) & 0x7FF);
    if (exponent == 0) {  // subnormal: scale into the normal range first (exact)
        x *= 18014398509481984.0;  // 2^54
        std::memcpy(&bits, &x, sizeof bits);
        exponent = static_cast<int>((bits >> 52) & 0x7FF) - 54;
    }
    exponent -= 1023;
    bits = (bits & 0x000FFFFFFFFFFFFFull) | 0x3FF0000000000000ull;  // mantissa in [1, 2)
    double m = 0;
    std::memcpy(&m, &bits, sizeof m);
    if (m > 1.4142135623730951) {
        m *= 0.5;
        exponent += 1;
    }
    // log(m) = 2 atanh(f), f = (m - 1) / (m + 1), |f| <= 0.1716: the odd series converges fast.
    const double f = (m - 1.0) / (m + 1.0);
    const double f2 = f * f;
    double term = f;
    double sum = 0.0;
    for (int k = 1; k < 40; k += 2) {
        sum += term / k;
        term *= f2;
        if (term < 1e-20 && term > -1e-20) break;
    }
    // ln 2 split in a high part with trailing zeros and a low part, so e * ln2_hi is exact.
    constexpr double ln2_hi = 6.93147180369123816490e-01;
    constexpr double ln2_lo = 1.90821492927058770002e-10;
    const double e = exponent;
    return e * ln2_hi + (2.0 * sum + e * ln2_lo);
}

}  // namespace cave
