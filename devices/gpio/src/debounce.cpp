#include "cave/gpio/debounce.hpp"

#include <algorithm>

namespace cave {

LineDebouncer::LineDebouncer(Nanoseconds window, bool initial) : window_(std::max<Nanoseconds>(window, 0)), stable_(initial), raw_(initial) {}

void LineDebouncer::reset(bool level) {
    stable_ = raw_ = level;
    unsettled_ = false;
    since_ = -1;
    have_last_ = false;
}

std::optional<DebouncedEdge> LineDebouncer::push(Nanoseconds t, bool level) {
    if (have_last_) t = std::max(t, last_);
    const std::optional<DebouncedEdge> settled = poll(t);
    last_ = t;
    have_last_ = true;
    unsettled_ = true;
    raw_ = level;
    if (level != stable_ && since_ < 0) since_ = t;
    return settled;
}

std::optional<DebouncedEdge> LineDebouncer::poll(Nanoseconds now) {
    if (!unsettled_ || now - last_ < window_) return std::nullopt;
    unsettled_ = false;
    const Nanoseconds since = since_;
    since_ = -1;
    if (raw_ == stable_) return std::nullopt;  // it came back: a glitch
    stable_ = raw_;
    return DebouncedEdge{since, last_ + window_, raw_};
}

}  // namespace cave
