// Text from outside made valid UTF-8 before it goes into JSON (cave/core/utf8.hpp).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <string>

#include "cave/core/utf8.hpp"

using namespace cave;

TEST(Utf8, ValidTextIsKeptAsItIs) {
    for (const std::string& s : {std::string(), std::string("trainee-17"), std::string("Feuerlöscher"), std::string("火災"),
                                 std::string("\xF0\x9F\x94\xA5"), std::string("a\0b", 3)}) {
        EXPECT_TRUE(is_valid_utf8(s)) << s;
        EXPECT_EQ(valid_utf8(s), s);
    }
}

TEST(Utf8, EachBadByteBecomesAReplacementCharacter) {
    const std::string r = "\xEF\xBF\xBD";
    EXPECT_EQ(valid_utf8("a\xB7z"), "a" + r + "z");  // a lone continuation byte (the fuzzer's find)
    EXPECT_EQ(valid_utf8("\xC3"), r);  // cut short
    EXPECT_EQ(valid_utf8("\xC0\xAF"), r + r);  // overlong '/'
    EXPECT_EQ(valid_utf8("\xED\xA0\x80"), r + r + r);  // a surrogate
    EXPECT_EQ(valid_utf8("\xF4\x90\x80\x80"), r + r + r + r);  // past U+10FFFF
    EXPECT_EQ(valid_utf8("\xFF\xFE"), r + r);
    EXPECT_EQ(valid_utf8("L\xC3\xB6sch\xC3"), "L\xC3\xB6sch" + r);  // what is good stays
}

TEST(Utf8, WhatItReturnsAlwaysGoesIntoJson) {
    std::string all;
    for (int b = 0; b < 256; ++b) all += static_cast<char>(b), all += static_cast<char>(255 - b);
    const std::string fixed = valid_utf8(all);
    EXPECT_TRUE(is_valid_utf8(fixed));
    EXPECT_NO_THROW((void)nlohmann::json(fixed).dump());
}
