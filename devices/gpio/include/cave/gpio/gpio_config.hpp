#pragma once
// Which GPIO chip and lines the extinguisher's sensors are wired to, and how to read them
// (content/devices/gpio-extinguisher.json documents every field; docs/gpio.md the wiring).
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "cave/core/clock.hpp"

namespace cave {

// The kernel's bias on the input (kernel 5.5 and later); as_is leaves it as the board set it.
enum class GpioBias : std::uint8_t { as_is, disable, pull_up, pull_down };
const char* to_string(GpioBias b);

struct GpioLineConfig {
    std::uint32_t offset = 0;  // the line's offset on the chip (what gpioinfo lists)
    std::optional<bool> active_low;  // unset: the config's active_low
};

struct GpioConfig {
    static constexpr std::uint32_t max_offset = 65535;
    static constexpr Nanoseconds max_debounce = 1'000'000'000;

    std::string chip = "gpiochip0";  // a name, a number, a /dev path or a label (gpiod_chip_open_lookup)
    bool active_low = true;  // contacts pull the line to ground; the pull-up holds it high
    GpioBias bias = GpioBias::as_is;
    Nanoseconds debounce = 5'000'000;  // the quiet time a level must hold; 0: none
    GpioLineConfig lever{17, {}};  // the squeeze lever's switch
    GpioLineConfig pin{27, {}};  // the safety pin's switch
    std::optional<GpioLineConfig> hose;  // the hose-holder switch, when there is one
};

// A configured line, resolved: its stream name ("lever", "pin", "hose") in stream order.
struct GpioLineSpec {
    std::string name;
    std::uint32_t offset = 0;
    bool active_low = true;
};
std::vector<GpioLineSpec> gpio_lines(const GpioConfig& config);

// Both throw ConfigError (a std::runtime_error) naming the file and the field:
//   content/devices/gpio-extinguisher.json: /lines/pin/offset: offset 17 is also the lever's line
GpioConfig parse_gpio_config(std::string_view json_text, std::string source_name);
GpioConfig load_gpio_config(const std::filesystem::path& path);

}  // namespace cave
