#include "cave/core/log.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace cave {

struct Captured {
    LogLevel level;
    std::string tag;
    std::string message;
};

class LogTest : public ::testing::Test {
protected:
    void SetUp() override {
        previous_level_ = log_level();
        previous_sink_ = set_log_sink([this](LogLevel l, std::string_view t, std::string_view m) {
            captured_.push_back({l, std::string(t), std::string(m)});
        });
    }
    void TearDown() override {
        set_log_sink(previous_sink_);
        set_log_level(previous_level_);
    }
    std::vector<Captured> captured_;
    LogLevel previous_level_{};
    LogSink previous_sink_;
};

TEST_F(LogTest, FormatsArgumentsWithTags) {
    set_log_level(LogLevel::debug);
    log_info("scene", "loaded {} entities from {}", 12, "demo.json");
    ASSERT_EQ(captured_.size(), 1u);
    EXPECT_EQ(captured_[0].level, LogLevel::info);
    EXPECT_EQ(captured_[0].tag, "scene");
    EXPECT_EQ(captured_[0].message, "loaded 12 entities from demo.json");
}

TEST_F(LogTest, FiltersBelowTheLevel) {
    set_log_level(LogLevel::warn);
    log_debug("a", "hidden");
    log_info("a", "hidden");
    log_warn("a", "shown");
    log_error("a", "shown {}", 2);
    ASSERT_EQ(captured_.size(), 2u);
    EXPECT_EQ(captured_[1].message, "shown 2");
    set_log_level(LogLevel::off);
    log_error("a", "hidden");
    EXPECT_EQ(captured_.size(), 2u);
}

TEST(Log, FormatHandlesSurplusAndMissingArguments) {
    EXPECT_EQ(format("no placeholders"), "no placeholders");
    EXPECT_EQ(format("{} and {}", 1), "1 and {}");
    EXPECT_EQ(format("{}", 1, 2), "1");
}

TEST(Log, ParsesLevelNames) {
    EXPECT_EQ(parse_log_level("debug"), LogLevel::debug);
    EXPECT_EQ(parse_log_level("off"), LogLevel::off);
    EXPECT_FALSE(parse_log_level("loud").has_value());
    EXPECT_EQ(to_string(LogLevel::warn), "warn");
}

}  // namespace cave
