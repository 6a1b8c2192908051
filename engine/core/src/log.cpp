#include "cave/core/log.hpp"

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <mutex>

namespace cave {

namespace {

LogLevel level_from_environment() {
    if (const char* env = std::getenv("CAVE_LOG")) {
        if (auto level = parse_log_level(env)) return *level;
        std::fprintf(stderr, "[warn] log: CAVE_LOG='%s' is not a level (trace, debug, info, warn, error, off)\n", env);
    }
    return LogLevel::info;
}

struct LogState {
    std::atomic<LogLevel> level{level_from_environment()};
    std::mutex mutex;
    LogSink sink;
};

LogState& state() {
    static LogState s;
    return s;
}

}  // namespace

std::optional<LogLevel> parse_log_level(std::string_view name) {
    for (auto level : {LogLevel::trace, LogLevel::debug, LogLevel::info, LogLevel::warn, LogLevel::error, LogLevel::off}) {
        if (name == to_string(level)) return level;
    }
    return std::nullopt;
}

std::string_view to_string(LogLevel level) {
    switch (level) {
        case LogLevel::trace: return "trace";
        case LogLevel::debug: return "debug";
        case LogLevel::info: return "info";
        case LogLevel::warn: return "warn";
        case LogLevel::error: return "error";
        case LogLevel::off: return "off";
    }
    return "?";
}

void set_log_level(LogLevel level) { state().level.store(level); }
LogLevel log_level() { return state().level.load(); }
bool log_enabled(LogLevel level) { return level != LogLevel::off && level >= state().level.load(std::memory_order_relaxed); }

LogSink set_log_sink(LogSink sink) {
    std::lock_guard lock(state().mutex);
    std::swap(state().sink, sink);
    return sink;
}

void log_write(LogLevel level, std::string_view tag, std::string_view message) {
    auto& s = state();
    std::lock_guard lock(s.mutex);
    if (s.sink) {
        s.sink(level, tag, message);
        return;
    }
    const std::string_view name = to_string(level);
    std::fprintf(stderr, "[%.*s] %.*s: %.*s\n", static_cast<int>(name.size()), name.data(), static_cast<int>(tag.size()), tag.data(),
                 static_cast<int>(message.size()), message.data());
}

}  // namespace cave
