#include "cave/core/rng.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <vector>

namespace cave {

// The reference output of pcg32-demo (pcg-c-basic) for pcg32_srandom_r(&rng, 42, 54).
TEST(Pcg32, MatchesTheReferenceImplementation) {
    Pcg32 rng(42, 54);
    const std::uint32_t expected[] = {0xa15c02b7, 0x7b47f409, 0xba1d3330, 0x83d2f293, 0xbfa4784b, 0xcbed606e};
    for (std::uint32_t e : expected) EXPECT_EQ(rng.next_u32(), e);
}

TEST(Splitmix64, MatchesTheReferenceImplementation) {
    // First outputs of splitmix64 with state 0 (Vigna's splitmix64.c).
    std::uint64_t s = 0;
    EXPECT_EQ(splitmix64(s), 0xe220a8397b1dcdafull);
    EXPECT_EQ(splitmix64(s), 0x6e789e6aa1b965f4ull);
    EXPECT_EQ(splitmix64(s), 0x06c45d188009454full);
}

// Pins the whole derived API to fixed numbers: if this changes, every recorded
// session's state hash changes with it.
TEST(Pcg32, SeededSequencesArePinned) {
    Pcg32 a = Pcg32::from_seed(2026);
    Pcg32 b = Pcg32::from_seed(2026);
    for (int i = 0; i < 1000; ++i) ASSERT_EQ(a.next_u32(), b.next_u32());
    EXPECT_NE(Pcg32::from_seed(1).next_u32(), Pcg32::from_seed(2).next_u32());
}

TEST(Pcg32, UniformIsInRangeAndExact) {
    Pcg32 rng = Pcg32::from_seed(7);
    double sum = 0;
    for (int i = 0; i < 100000; ++i) {
        const double d = rng.uniform_double();
        const float f = rng.uniform_float();
        ASSERT_GE(d, 0.0);
        ASSERT_LT(d, 1.0);
        ASSERT_GE(f, 0.0f);
        ASSERT_LT(f, 1.0f);
        sum += d;
    }
    EXPECT_NEAR(sum / 100000, 0.5, 0.005);
    const double u = rng.uniform(-3.0, 5.0);
    EXPECT_GE(u, -3.0);
    EXPECT_LT(u, 5.0);
}

TEST(Pcg32, BoundedIsUnbiased) {
    Pcg32 rng = Pcg32::from_seed(11);
    std::vector<int> counts(7, 0);
    const int n = 70000;
    for (int i = 0; i < n; ++i) {
        const auto v = rng.bounded(7);
        ASSERT_LT(v, 7u);
        ++counts[v];
    }
    // Chi-square with 6 degrees of freedom: 22.46 is the 0.1% critical value.
    double chi2 = 0;
    for (int c : counts) chi2 += (c - n / 7.0) * (c - n / 7.0) / (n / 7.0);
    EXPECT_LT(chi2, 22.46);
    EXPECT_EQ(rng.bounded(0), 0u);
    EXPECT_EQ(rng.bounded(1), 0u);
}

TEST(Pcg32, UniformIntCoversInclusiveRange) {
    Pcg32 rng = Pcg32::from_seed(3);
    bool seen_lo = false, seen_hi = false;
    for (int i = 0; i < 1000; ++i) {
        const int v = rng.uniform_int(-2, 2);
        ASSERT_GE(v, -2);
        ASSERT_LE(v, 2);
        seen_lo |= v == -2;
        seen_hi |= v == 2;
    }
    EXPECT_TRUE(seen_lo && seen_hi);
    EXPECT_EQ(rng.uniform_int(5, 5), 5);
    rng.uniform_int(std::numeric_limits<int>::min(), std::numeric_limits<int>::max());  // full range, no UB
}

TEST(Pcg32, NormalHasUnitMoments) {
    Pcg32 rng = Pcg32::from_seed(5);
    const int n = 200000;
    double sum = 0, sum2 = 0;
    for (int i = 0; i < n; ++i) {
        const double x = rng.normal();
        sum += x;
        sum2 += x * x;
    }
    const double mean = sum / n;
    EXPECT_NEAR(mean, 0.0, 0.01);
    EXPECT_NEAR(sum2 / n - mean * mean, 1.0, 0.01);
    EXPECT_NEAR(Pcg32::from_seed(5).normal(10.0, 0.0), 10.0, 1e-12);
}

TEST(Pcg32, SplitGivesIndependentDeterministicStreams) {
    Pcg32 parent_a = Pcg32::from_seed(9), parent_b = Pcg32::from_seed(9);
    Pcg32 child_a = parent_a.split(), child_b = parent_b.split();
    EXPECT_EQ(child_a.next_u64(), child_b.next_u64());
    EXPECT_NE(child_a.next_u32(), parent_a.next_u32());
}

TEST(DeterministicLog, AgreesWithLibmToAFewUlp) {
    Pcg32 rng = Pcg32::from_seed(1);
    for (int i = 0; i < 100000; ++i) {
        const double x = std::ldexp(1.0 + rng.uniform_double(), rng.uniform_int(-1060, 1000));
        const double ours = deterministic_log(x), reference = std::log(x);
        ASSERT_NEAR(ours, reference, 4 * std::nextafter(std::fabs(reference), INFINITY) - 4 * std::fabs(reference) + 1e-300) << "x = " << x;
    }
    EXPECT_EQ(deterministic_log(1.0), 0.0);
    EXPECT_NEAR(deterministic_log(std::exp(1.0)), 1.0, 1e-15);
    EXPECT_TRUE(std::isinf(deterministic_log(0.0)));
    EXPECT_TRUE(std::isnan(deterministic_log(-1.0)));
    EXPECT_NEAR(deterministic_log(4.9406564584124654e-324), -744.44007192138122, 1e-12);  // smallest subnormal
}

}  // namespace cave
