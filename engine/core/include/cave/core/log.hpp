#pragma once
// Logging with levels and subsystem tags: log_info("scene", "loaded {} entities", n).
//
// "{}" in the format is replaced by the next argument (written with operator<<).
// The level comes from the CAVE_LOG environment variable (trace, debug, info, warn,
// error, off; default info) or set_log_level(). The sink is stderr unless replaced
// (tests capture messages with set_log_sink). Logging is the one process-wide service
// of the engine: messages from anywhere go to the one place a user reads.
#include <functional>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>

namespace cave {

enum class LogLevel { trace, debug, info, warn, error, off };

std::optional<LogLevel> parse_log_level(std::string_view name);
std::string_view to_string(LogLevel level);

void set_log_level(LogLevel level);
LogLevel log_level();
bool log_enabled(LogLevel level);

using LogSink = std::function<void(LogLevel, std::string_view tag, std::string_view message)>;
// Replaces the sink; an empty function restores stderr. Returns the previous sink.
LogSink set_log_sink(LogSink sink);

void log_write(LogLevel level, std::string_view tag, std::string_view message);

namespace detail {
inline void format_into(std::ostringstream& out, std::string_view fmt) { out << fmt; }
template <class First, class... Rest>
void format_into(std::ostringstream& out, std::string_view fmt, const First& first, const Rest&... rest) {
    const auto pos = fmt.find("{}");
    if (pos == std::string_view::npos) {
        out << fmt;
        return;
    }
    out << fmt.substr(0, pos) << first;
    format_into(out, fmt.substr(pos + 2), rest...);
}
}  // namespace detail

template <class... Args>
std::string format(std::string_view fmt, const Args&... args) {
    std::ostringstream out;
    detail::format_into(out, fmt, args...);
    return out.str();
}

template <class... Args>
void log(LogLevel level, std::string_view tag, std::string_view fmt, const Args&... args) {
    if (log_enabled(level)) log_write(level, tag, format(fmt, args...));
}
template <class... Args>
void log_debug(std::string_view tag, std::string_view fmt, const Args&... args) {
    log(LogLevel::debug, tag, fmt, args...);
}
template <class... Args>
void log_info(std::string_view tag, std::string_view fmt, const Args&... args) {
    log(LogLevel::info, tag, fmt, args...);
}
template <class... Args>
void log_warn(std::string_view tag, std::string_view fmt, const Args&... args) {
    log(LogLevel::warn, tag, fmt, args...);
}
template <class... Args>
void log_error(std::string_view tag, std::string_view fmt, const Args&... args) {
    log(LogLevel::error, tag, fmt, args...);
}

}  // namespace cave
