#include "cave/core/hash.hpp"

#include <gtest/gtest.h>

#include <array>
#include <vector>

namespace cave {

// Published FNV-1a 64-bit test vectors (Fowler/Noll/Vo).
TEST(Fnv1a64, MatchesPublishedVectors) {
    EXPECT_EQ(fnv1a64(""), 0xcbf29ce484222325ull);
    EXPECT_EQ(fnv1a64("a"), 0xaf63dc4c8601ec8cull);
    EXPECT_EQ(fnv1a64("foobar"), 0x85944171f73967e8ull);
}

struct Pod {
    float x, y, z;
    std::uint32_t id;
};

TEST(StateHasher, SpansIncludeTheirLength) {
    const std::vector<std::uint8_t> ab = {1, 2};
    StateHasher one, two;
    one.span(std::span<const std::uint8_t>(ab));
    two.span(std::span<const std::uint8_t>(ab.data(), 1)).span(std::span<const std::uint8_t>(ab.data() + 1, 1));
    EXPECT_NE(one.digest(), two.digest());
}

TEST(StateHasher, PodSpansHashByValue) {
    std::array<Pod, 3> a{{{1, 2, 3, 4}, {5, 6, 7, 8}, {9, 10, 11, 12}}};
    auto b = a;
    EXPECT_EQ(StateHasher{}.span(std::span<const Pod>(a)).digest(), StateHasher{}.span(std::span<const Pod>(b)).digest());
    b[2].z = 11.0001f;
    EXPECT_NE(StateHasher{}.span(std::span<const Pod>(a)).digest(), StateHasher{}.span(std::span<const Pod>(b)).digest());
}

TEST(StateHasher, OrderMatters) {
    EXPECT_NE(StateHasher{}.value(1).value(2).digest(), StateHasher{}.value(2).value(1).digest());
    EXPECT_NE(StateHasher{}.string("ab").string("c").digest(), StateHasher{}.string("a").string("bc").digest());
}

}  // namespace cave
