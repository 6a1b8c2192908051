#include "cave/gpio/gpio_config.hpp"

#include <cmath>

#include "cave/core/config.hpp"

namespace cave {

namespace {

constexpr const char* bias_names[] = {"as-is", "disable", "pull-up", "pull-down"};
constexpr const char* line_names[] = {"lever", "pin", "hose"};

GpioBias read_bias(const ConfigNode& node) {
    const std::string name = node.as_string();
    for (std::size_t i = 0; i < std::size(bias_names); ++i)
        if (name == bias_names[i]) return static_cast<GpioBias>(i);
    node.fail("unknown bias \"" + name + "\" (expected as-is, disable, pull-up or pull-down)");
}

Nanoseconds read_debounce(const ConfigNode& node) {
    if (!node.is_number()) node.fail_expected("a number of milliseconds");
    const double ms = node.as_double();
    const double max_ms = ns_to_seconds(GpioConfig::max_debounce) * 1e3;
    if (!(ms >= 0 && ms <= max_ms))
        node.fail("debounce of " + node.json().dump() + " ms is out of range (0 to " + std::to_string(static_cast<int>(max_ms)) + " ms)");
    return static_cast<Nanoseconds>(std::llround(ms * 1e6));
}

GpioLineConfig read_line(const ConfigNode& node) {
    node.expect_object();
    node.expect_only({"offset", "active_low", "description"});
    GpioLineConfig line;
    const ConfigNode offset = node["offset"];
    const std::int64_t v = offset.as_int();
    if (v < 0 || v > GpioConfig::max_offset)
        offset.fail("line offset " + std::to_string(v) + " is out of range (0 to " + std::to_string(GpioConfig::max_offset) + ")");
    line.offset = static_cast<std::uint32_t>(v);
    if (auto low = node.find("active_low")) line.active_low = low->as_bool();
    return line;
}

}  // namespace

const char* to_string(GpioBias b) { return bias_names[static_cast<std::size_t>(b)]; }

std::vector<GpioLineSpec> gpio_lines(const GpioConfig& config) {
    std::vector<GpioLineSpec> out;
    const auto add = [&](const char* name, const GpioLineConfig& line) {
        out.push_back({name, line.offset, line.active_low.value_or(config.active_low)});
    };
    add("lever", config.lever);
    add("pin", config.pin);
    if (config.hose) add("hose", *config.hose);
    return out;
}

namespace {

GpioConfig read_gpio_config(const JsonDocument& doc) {
    const ConfigNode root(doc);
    root.expect_object();
    root.expect_only({"description", "chip", "active_low", "bias", "debounce_ms", "lines"});
    GpioConfig config;
    if (auto chip = root.find("chip")) {
        config.chip = chip->as_string();
        if (config.chip.empty()) chip->fail("the chip is empty (a name such as \"gpiochip0\", a number, a /dev path or a label)");
    }
    config.active_low = root.get_or("active_low", config.active_low);
    if (auto bias = root.find("bias")) config.bias = read_bias(*bias);
    if (auto debounce = root.find("debounce_ms")) config.debounce = read_debounce(*debounce);
    if (auto lines = root.find("lines")) {
        lines->expect_object();
        for (const std::string& key : lines->keys()) {
            bool known = false;
            for (const char* name : line_names) known = known || key == name;
            if (!known) (*lines)[key].fail("unknown line \"" + key + "\" (the lines are lever, pin and hose)");
        }
        if (auto n = lines->find("lever")) config.lever = read_line(*n);
        if (auto n = lines->find("pin")) config.pin = read_line(*n);
        if (auto n = lines->find("hose")) config.hose = read_line(*n);
        // Two sensors on one line cannot both be read: report it where the file set it.
        const std::vector<GpioLineSpec> specs = gpio_lines(config);
        for (std::size_t i = 1; i < specs.size(); ++i)
            for (std::size_t j = 0; j < i; ++j) {
                if (specs[i].offset != specs[j].offset) continue;
                const bool i_set = lines->has(specs[i].name);
                const GpioLineSpec& here = i_set ? specs[i] : specs[j];
                const GpioLineSpec& other = i_set ? specs[j] : specs[i];
                const std::string note = lines->has(other.name) ? "" : " (its default; give the " + other.name + " its own offset)";
                (*lines)[here.name]["offset"].fail("offset " + std::to_string(here.offset) + " is also the " + other.name + "'s line" + note);
            }
    }
    return config;
}

}  // namespace

GpioConfig parse_gpio_config(std::string_view json_text, std::string source_name) {
    return read_gpio_config(parse_json(json_text, std::move(source_name)));
}

GpioConfig load_gpio_config(const std::filesystem::path& path) { return read_gpio_config(load_json_file(path)); }

}  // namespace cave
