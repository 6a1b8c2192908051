#include "cave/options/args.hpp"

#include <sstream>

#include <cerrno>
#include <cstdlib>

namespace cave::cli {

Args::Args(const std::vector<std::string>& argv, const OptionSpec& spec) {
    for (std::size_t i = 0; i < argv.size(); ++i) {
        const std::string& arg = argv[i];
        if (arg.size() > 2 && arg.rfind("--", 0) == 0) {
            std::string name = arg.substr(2);
            std::optional<std::string> inline_value;
            if (auto eq = name.find('='); eq != std::string::npos) {
                inline_value = name.substr(eq + 1);
                name = name.substr(0, eq);
            }
            if (spec.flags.count(name)) {
                if (inline_value) throw UsageError("option --" + name + " takes no value");
                flags_.insert(name);
            } else if (spec.with_value.count(name)) {
                if (inline_value) values_[name] = *inline_value;
                else if (i + 1 < argv.size()) values_[name] = argv[++i];
                else throw UsageError("option --" + name + " needs a value");
            } else {
                throw UsageError("unknown option --" + name);
            }
        } else if (arg == "-h") {
            flags_.insert("help");
        } else {
            if (positional_.size() >= spec.max_positional) throw UsageError("unexpected argument '" + arg + "'");
            positional_.push_back(arg);
        }
    }
}

std::optional<std::string> Args::value(const std::string& name) const {
    auto it = values_.find(name);
    if (it == values_.end()) return std::nullopt;
    return it->second;
}

std::string Args::value_or(const std::string& name, const std::string& fallback) const { return value(name).value_or(fallback); }

long long Args::integer_or(const std::string& name, long long fallback, long long min, long long max) const {
    auto text = value(name);
    if (!text) return fallback;
    errno = 0;
    char* end = nullptr;
    const long long v = std::strtoll(text->c_str(), &end, 10);
    if (text->empty() || *end != '\0' || errno != 0 || v < min || v > max) {
        throw UsageError("--" + name + " expects an integer from " + std::to_string(min) + " to " + std::to_string(max) + ", got '" + *text + "'");
    }
    return v;
}

double Args::number_or(const std::string& name, double fallback, double min, double max) const {
    auto text = value(name);
    if (!text) return fallback;
    errno = 0;
    char* end = nullptr;
    const double v = std::strtod(text->c_str(), &end);
    if (text->empty() || *end != '\0' || errno != 0 || !(v >= min && v <= max)) {
        throw UsageError("--" + name + " expects a number from " + std::to_string(min) + " to " + std::to_string(max) + ", got '" + *text + "'");
    }
    return v;
}

std::optional<std::vector<double>> Args::number_list(const std::string& name, double min, double max) const {
    auto text = value(name);
    if (!text) return std::nullopt;
    std::vector<double> out;
    const char* p = text->c_str();
    while (true) {
        errno = 0;
        char* end = nullptr;
        const double v = std::strtod(p, &end);
        if (end == p || errno != 0 || !(v >= min && v <= max) || (*end != ',' && *end != '\0')) {
            throw UsageError("--" + name + " expects comma-separated numbers from " + std::to_string(min) + " to " + std::to_string(max) + ", got '" +
                             *text + "'");
        }
        out.push_back(v);
        if (*end == '\0') break;
        p = end + 1;
    }
    return out;
}

std::vector<std::string> split_list(const std::string& text) {
    std::vector<std::string> out;
    std::stringstream in(text);
    for (std::string item; std::getline(in, item, ',');)
        if (!item.empty()) out.push_back(item);
    return out;
}

}  // namespace cave::cli
