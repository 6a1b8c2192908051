#pragma once
// Software debounce for one GPIO line (libgpiod 1.6 has none; the v2 kernel uAPI's
// hardware debounce is not reachable through it).
//
// A mechanical contact chatters for a few milliseconds when it closes or opens. The
// debouncer takes every raw edge the kernel reports, (time, level), and accepts a new
// level only once the line has been quiet -- no raw edge at all -- for the window:
//   - chatter shorter than the window never shows;
//   - a glitch that returns to the old level before the line settles is swallowed;
//   - a real press (or release) longer than the window is kept;
//   - the accepted edge carries the time of the first raw edge that left the old stable
//     level (the moment the contact really moved), and `settled` says when it was known
//     (the last raw edge + the window: the latency the window costs).
// Raw edges need not alternate (the kernel reads the level after the interrupt, so a
// bounce can report two rising edges in a row); every one restarts the quiet time.
// Times are nanoseconds on one monotonic clock; one going backwards counts as the last.
#include <optional>

#include "cave/core/clock.hpp"

namespace cave {

struct DebouncedEdge {
    Nanoseconds time = 0;  // the first raw edge towards the new level
    Nanoseconds settled = 0;  // when the line had been quiet for the window
    bool active = false;  // the new level
};

class LineDebouncer {
public:
    explicit LineDebouncer(Nanoseconds window = 5'000'000, bool initial = false);

    // Forgets any pending edge; the line is `level` now (read at connect).
    void reset(bool level);
    // A raw edge: the line is at `level` from time `t` on. Returns the previous pending
    // edge if the line had settled before `t`.
    std::optional<DebouncedEdge> push(Nanoseconds t, bool level);
    // The pending edge if the line has been quiet for the window by `now`.
    std::optional<DebouncedEdge> poll(Nanoseconds now);

    bool stable() const { return stable_; }  // the accepted level
    bool pending() const { return unsettled_; }
    // When poll() will next have an answer; only meaningful while pending().
    Nanoseconds deadline() const { return last_ + window_; }
    Nanoseconds window() const { return window_; }

private:
    Nanoseconds window_;
    bool stable_;
    bool raw_;
    bool unsettled_ = false;  // a raw edge came less than the window ago
    Nanoseconds last_ = 0;  // the last raw edge
    Nanoseconds since_ = -1;  // the first raw edge away from stable_ in this burst; -1: none
    bool have_last_ = false;
};

}  // namespace cave
