// The GPIO config: defaults, the shipped file, and errors that name the file and the field.
#include <gtest/gtest.h>

#include <string>

#include "cave/core/config.hpp"
#include "cave/core/rng.hpp"
#include "cave/gpio/gpio_config.hpp"

using namespace cave;

namespace {

// The message of the ConfigError that parsing `json` throws ("" if it does not).
std::string error_of(const std::string& json) {
    try {
        parse_gpio_config(json, "gpio.json");
    } catch (const ConfigError& e) {
        return e.what();
    }
    return "";
}

}  // namespace

TEST(GpioConfig, DefaultsWhenTheFileSaysNothing) {
    const GpioConfig c = parse_gpio_config("{}", "gpio.json");
    EXPECT_EQ(c.chip, "gpiochip0");
    EXPECT_EQ(c.lever.offset, 17u);
    EXPECT_EQ(c.pin.offset, 27u);
    EXPECT_FALSE(c.hose);
    EXPECT_TRUE(c.active_low);
    EXPECT_EQ(c.bias, GpioBias::as_is);
    EXPECT_EQ(c.debounce, 5'000'000);
    const auto lines = gpio_lines(c);
    ASSERT_EQ(lines.size(), 2u);
    EXPECT_EQ(lines[0].name, "lever");
    EXPECT_EQ(lines[1].name, "pin");
    EXPECT_TRUE(lines[1].active_low);
}

TEST(GpioConfig, ReadsEveryField) {
    const GpioConfig c = parse_gpio_config(R"({
        "description": "bench rig", "chip": "pinctrl-bcm2711", "active_low": false, "bias": "pull-up",
        "debounce_ms": 2.5,
        "lines": {"lever": {"offset": 5}, "pin": {"offset": 6, "active_low": true}, "hose": {"offset": 13, "description": "holder"}}})",
                                           "gpio.json");
    EXPECT_EQ(c.chip, "pinctrl-bcm2711");
    EXPECT_EQ(c.bias, GpioBias::pull_up);
    EXPECT_EQ(c.debounce, 2'500'000);
    const auto lines = gpio_lines(c);
    ASSERT_EQ(lines.size(), 3u);
    EXPECT_EQ(lines[0].offset, 5u);
    EXPECT_FALSE(lines[0].active_low);  // the file's default
    EXPECT_TRUE(lines[1].active_low);  // its own
    EXPECT_EQ(lines[2].name, "hose");
    EXPECT_EQ(lines[2].offset, 13u);
    EXPECT_STREQ(to_string(c.bias), "pull-up");
}

TEST(GpioConfig, TheShippedFileLoads) {
    const GpioConfig c = load_gpio_config(CAVE_CONTENT_DIR "/devices/gpio-extinguisher.json");
    const GpioConfig defaults;
    EXPECT_EQ(c.chip, defaults.chip);
    EXPECT_EQ(c.lever.offset, defaults.lever.offset);
    EXPECT_EQ(c.pin.offset, defaults.pin.offset);
    EXPECT_EQ(c.debounce, defaults.debounce);
    EXPECT_EQ(c.active_low, defaults.active_low);
}

TEST(GpioConfig, ErrorsNameTheFileAndTheField) {
    EXPECT_EQ(error_of(R"({"lines": {"nozzle": {"offset": 4}}})"),
              "gpio.json: /lines/nozzle: unknown line \"nozzle\" (the lines are lever, pin and hose)");
    EXPECT_EQ(error_of(R"({"lines": {"lever": {}}})"), "gpio.json: /lines/lever: missing required field \"offset\"");
    EXPECT_EQ(error_of(R"({"lines": {"lever": {"offset": -1}}})"), "gpio.json: /lines/lever/offset: line offset -1 is out of range (0 to 65535)");
    EXPECT_EQ(error_of(R"({"lines": {"pin": {"offset": 70000}}})"), "gpio.json: /lines/pin/offset: line offset 70000 is out of range (0 to 65535)");
    EXPECT_NE(error_of(R"({"lines": {"pin": {"offset": 1e30}}})").find("/lines/pin/offset: expected an integer"), std::string::npos);
    EXPECT_NE(error_of(R"({"lines": {"pin": {"offset": 2.5}}})").find("/lines/pin/offset: expected an integer"), std::string::npos);
    EXPECT_NE(error_of(R"({"lines": {"pin": {"offset": "27"}}})").find("/lines/pin/offset: expected an integer, got a string"), std::string::npos);
    EXPECT_EQ(error_of(R"({"debounce_ms": -1})"), "gpio.json: /debounce_ms: debounce of -1 ms is out of range (0 to 1000 ms)");
    EXPECT_EQ(error_of(R"({"debounce_ms": 5000})"), "gpio.json: /debounce_ms: debounce of 5000 ms is out of range (0 to 1000 ms)");
    EXPECT_EQ(error_of(R"({"debounce_ms": "5"})"), "gpio.json: /debounce_ms: expected a number of milliseconds, got a string");
    EXPECT_EQ(error_of(R"({"bias": "up"})"), "gpio.json: /bias: unknown bias \"up\" (expected as-is, disable, pull-up or pull-down)");
    EXPECT_NE(error_of(R"({"chip": ""})").find("gpio.json: /chip: the chip is empty"), std::string::npos);
    EXPECT_NE(error_of(R"({"chip": 0})").find("gpio.json: /chip: expected a string"), std::string::npos);
    EXPECT_NE(error_of(R"({"active_low": "yes"})").find("gpio.json: /active_low: expected true or false"), std::string::npos);
    EXPECT_NE(error_of(R"({"debounce": 5})").find("gpio.json: /debounce: unknown field \"debounce\""), std::string::npos);
    EXPECT_NE(error_of(R"({"lines": {"lever": {"offset": 3, "pull": 1}}})").find("/lines/lever/pull: unknown field"), std::string::npos);
    EXPECT_NE(error_of(R"({"lines": {"lever": 17}})").find("/lines/lever: expected an object, got a number (17)"), std::string::npos);
    EXPECT_NE(error_of(R"({"lines": [17, 27]})").find("gpio.json: /lines: expected an object"), std::string::npos);
    EXPECT_NE(error_of(R"([])").find("gpio.json: (root): expected an object"), std::string::npos);
    EXPECT_NE(error_of(R"({"chip": "gpiochip0",)").find("gpio.json: (root): malformed JSON at line 1"), std::string::npos);
}

TEST(GpioConfig, TwoSensorsOnOneLineAreAnError) {
    EXPECT_EQ(error_of(R"({"lines": {"lever": {"offset": 4}, "pin": {"offset": 4}}})"),
              "gpio.json: /lines/pin/offset: offset 4 is also the lever's line");
    EXPECT_EQ(error_of(R"({"lines": {"hose": {"offset": 27}}})"),
              "gpio.json: /lines/hose/offset: offset 27 is also the pin's line (its default; give the pin its own offset)");
    EXPECT_EQ(error_of(R"({"lines": {"lever": {"offset": 27}}})"),
              "gpio.json: /lines/lever/offset: offset 27 is also the pin's line (its default; give the pin its own offset)");
    EXPECT_EQ(error_of(R"({"lines": {"lever": {"offset": 1}, "pin": {"offset": 2}, "hose": {"offset": 1}}})"),
              "gpio.json: /lines/hose/offset: offset 1 is also the lever's line");
}

TEST(GpioConfig, AMissingFileNamesIt) {
    try {
        load_gpio_config("/nonexistent/gpio-extinguisher.json");
        FAIL() << "no error";
    } catch (const ConfigError& e) {
        EXPECT_NE(std::string(e.what()).find("/nonexistent/gpio-extinguisher.json"), std::string::npos);
    }
}

TEST(GpioConfig, GarbageOnlyEverThrowsConfigError) {
    // Mutations of a valid file: bytes dropped, changed, doubled. Parsing either succeeds
    // or throws ConfigError; never anything else, never a crash.
    const std::string valid = R"({"chip": "gpiochip0", "active_low": true, "bias": "pull-up", "debounce_ms": 5,
                                  "lines": {"lever": {"offset": 17}, "pin": {"offset": 27}, "hose": {"offset": 22}}})";
    Pcg32 rng = Pcg32::from_seed(2024);
    const char alphabet[] = "{}[]\":,-0123456789.eE truefalsnul\\/lever pin hose offset";
    int rejected = 0;
    for (int i = 0; i < 2000; ++i) {
        std::string text = valid;
        const std::uint32_t edits = 1 + rng.bounded(4);
        for (std::uint32_t k = 0; k < edits && !text.empty(); ++k) {
            const std::size_t at = rng.bounded(static_cast<std::uint32_t>(text.size()));
            switch (rng.bounded(3)) {
                case 0: text.erase(at, 1); break;
                case 1: text[at] = alphabet[rng.bounded(sizeof(alphabet) - 1)]; break;
                default: text.insert(at, 1, alphabet[rng.bounded(sizeof(alphabet) - 1)]); break;
            }
        }
        try {
            const GpioConfig c = parse_gpio_config(text, "fuzz.json");
            const auto lines = gpio_lines(c);
            for (std::size_t a = 0; a < lines.size(); ++a) {
                EXPECT_LE(lines[a].offset, GpioConfig::max_offset);
                for (std::size_t b = 0; b < a; ++b) EXPECT_NE(lines[a].offset, lines[b].offset) << text;
            }
            EXPECT_GE(c.debounce, 0);
            EXPECT_LE(c.debounce, GpioConfig::max_debounce);
        } catch (const ConfigError& e) {
            EXPECT_EQ(std::string(e.what()).rfind("fuzz.json: ", 0), 0u) << e.what();
            ++rejected;
        }
    }
    EXPECT_GT(rejected, 0);
}
