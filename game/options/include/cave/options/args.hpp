#pragma once
// Command-line parsing for the subcommands: --name VALUE, --name=VALUE, --flag, and
// positional arguments. Errors are UsageError with a message naming the option.
#include <map>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace cave::cli {

class UsageError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

struct OptionSpec {
    std::set<std::string> with_value;  // e.g. "scene", "frames"
    std::set<std::string> flags;  // e.g. "help", "json"
    std::size_t max_positional = 0;
};

class Args {
public:
    Args(const std::vector<std::string>& argv, const OptionSpec& spec);

    bool flag(const std::string& name) const { return flags_.count(name) != 0; }
    std::optional<std::string> value(const std::string& name) const;
    std::string value_or(const std::string& name, const std::string& fallback) const;
    // Numeric options, range-checked; UsageError names the option on bad input.
    long long integer_or(const std::string& name, long long fallback, long long min, long long max) const;
    double number_or(const std::string& name, double fallback, double min, double max) const;
    // A comma-separated list of numbers, each in [min, max]; none when the option is absent.
    std::optional<std::vector<double>> number_list(const std::string& name, double min, double max) const;
    const std::vector<std::string>& positional() const { return positional_; }

private:
    std::map<std::string, std::string> values_;
    std::set<std::string> flags_;
    std::vector<std::string> positional_;
};

// "a,b,,c" -> {"a", "b", "c"}: a comma-separated option value, empty items dropped.
std::vector<std::string> split_list(const std::string& text);

}  // namespace cave::cli
