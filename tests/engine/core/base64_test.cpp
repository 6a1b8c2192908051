// Base64 against RFC 4648's test vectors (section 10).
#include <gtest/gtest.h>

#include "cave/core/base64.hpp"

using namespace cave;

TEST(Base64, TheRfcTestVectors) {
    EXPECT_EQ(base64(""), "");
    EXPECT_EQ(base64("f"), "Zg==");
    EXPECT_EQ(base64("fo"), "Zm8=");
    EXPECT_EQ(base64("foo"), "Zm9v");
    EXPECT_EQ(base64("foob"), "Zm9vYg==");
    EXPECT_EQ(base64("fooba"), "Zm9vYmE=");
    EXPECT_EQ(base64("foobar"), "Zm9vYmFy");
}

TEST(Base64, EveryByteValueSurvives) {
    const std::uint8_t bytes[] = {0x00, 0xFF, 0xFE, 0x80, 0x7F};
    EXPECT_EQ(base64(std::span<const std::uint8_t>(bytes)), "AP/+gH8=");
}
