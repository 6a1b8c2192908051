#pragma once
// The GPIO event simulator: a scripted timeline of real contact transitions turned into
// the raw edges a chip reports, contact bounce included, deterministic from a seed.
#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

#include "cave/core/clock.hpp"
#include "cave/core/rng.hpp"

namespace cave {

// One raw edge as the kernel reports it: the line (by stream index) is at `active` from `time` on.
struct RawGpioEdge {
    std::uint16_t stream = 0;
    Nanoseconds time = 0;
    bool active = false;
};

struct BounceModel {
    std::uint32_t min_chatter = 2, max_chatter = 6;  // chatter edges after each transition (rounded to pairs)
    Nanoseconds span = 3'000'000;  // all within this time after the transition
};

class BouncingEdgeTimeline {
public:
    // The real transitions, in time order, each a RawGpioEdge; nullopt when there are no more.
    using Script = std::function<std::optional<RawGpioEdge>()>;
    // `open_ended`: a script returning nullopt has nothing yet (it is asked again), rather
    // than nothing more.
    BouncingEdgeTimeline(Script script, std::uint64_t seed, BounceModel model = {}, bool open_ended = false);

    // The next raw edge in time order (ties: the order they were made), nullopt at the end.
    std::optional<RawGpioEdge> peek();
    void pop();  // drops what peek() returned

private:
    void expand(const RawGpioEdge& transition);
    bool level_of(std::uint16_t stream) const;

    Script script_;
    Pcg32 rng_;
    BounceModel model_;
    std::optional<RawGpioEdge> next_transition_;
    bool script_done_ = false;
    bool open_ended_ = false;
    std::vector<RawGpioEdge> queued_;  // sorted by time
    std::vector<bool> handed_level_;  // per stream, after the last edge handed out
};

// The extinguisher's script, streams 0 lever, 1 pin, 2 hose: the pin pulled at 1 s, the
// hose lifted at 1.5 s (when `with_hose`), the lever squeezed from 2 s to 4 s of every 5 s.
BouncingEdgeTimeline::Script extinguisher_script(bool with_hose);

}  // namespace cave
