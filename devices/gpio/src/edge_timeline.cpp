#include "cave/gpio/edge_timeline.hpp"

#include <algorithm>

namespace cave {

BouncingEdgeTimeline::BouncingEdgeTimeline(Script script, std::uint64_t seed, BounceModel model, bool open_ended)
    : script_(std::move(script)), rng_(Pcg32::from_seed(seed)), model_(model), open_ended_(open_ended) {}

bool BouncingEdgeTimeline::level_of(std::uint16_t stream) const {
    for (auto it = queued_.rbegin(); it != queued_.rend(); ++it)
        if (it->stream == stream) return it->active;
    return stream < handed_level_.size() && handed_level_[stream];
}

// A transition: the edge itself, then chatter -- pairs of edges away and back -- at
// random times within the span. A later transition of the same line cuts the earlier
// one's chatter short (a contact cannot bounce after it has moved on).
void BouncingEdgeTimeline::expand(const RawGpioEdge& transition) {
    std::erase_if(queued_, [&](const RawGpioEdge& e) { return e.stream == transition.stream && e.time >= transition.time; });
    if (level_of(transition.stream) == transition.active) return;  // already there
    const auto insert = [&](RawGpioEdge e) {
        queued_.insert(std::upper_bound(queued_.begin(), queued_.end(), e.time, [](Nanoseconds t, const RawGpioEdge& q) { return t < q.time; }), e);
    };
    insert(transition);
    if (model_.span < 2 || model_.max_chatter < 2) return;
    const auto lo = static_cast<std::int32_t>((model_.min_chatter + 1) / 2);
    const auto hi = std::max(lo, static_cast<std::int32_t>(model_.max_chatter / 2));
    const std::int32_t pairs = rng_.uniform_int(std::max(lo, 1), std::max(hi, 1));
    std::vector<Nanoseconds> offsets(static_cast<std::size_t>(2 * pairs));
    for (Nanoseconds& o : offsets) o = 1 + static_cast<Nanoseconds>(rng_.uniform_double() * static_cast<double>(model_.span - 1));
    std::sort(offsets.begin(), offsets.end());
    for (std::size_t i = 0; i < offsets.size(); ++i) {
        if (i > 0 && offsets[i] <= offsets[i - 1]) offsets[i] = offsets[i - 1] + 1;
        const bool away = i % 2 == 0;
        insert({transition.stream, transition.time + offsets[i], away ? !transition.active : transition.active});
    }
}

std::optional<RawGpioEdge> BouncingEdgeTimeline::peek() {
    for (;;) {
        if (!next_transition_ && !script_done_) {
            next_transition_ = script_ ? script_() : std::nullopt;
            script_done_ = !next_transition_ && !open_ended_;
        }
        // A transition's edges all come at or after its time, so once the next one is
        // later than the earliest queued edge, that edge is final.
        if (!next_transition_ || (!queued_.empty() && next_transition_->time > queued_.front().time)) break;
        expand(*next_transition_);
        next_transition_.reset();
    }
    if (queued_.empty()) return std::nullopt;
    return queued_.front();
}

void BouncingEdgeTimeline::pop() {
    if (!peek()) return;
    const RawGpioEdge e = queued_.front();
    queued_.erase(queued_.begin());
    if (e.stream >= handed_level_.size()) handed_level_.resize(std::size_t{e.stream} + 1, false);
    handed_level_[e.stream] = e.active;
}

BouncingEdgeTimeline::Script extinguisher_script(bool with_hose) {
    return [with_hose, n = std::int64_t{0}]() mutable -> std::optional<RawGpioEdge> {
        constexpr Nanoseconds s = 1'000'000'000;
        const std::int64_t i = n++;
        if (i == 0) return RawGpioEdge{1, 1 * s, true};  // the safety pin pulled
        if (with_hose && i == 1) return RawGpioEdge{2, 3 * s / 2, true};  // the hose lifted
        const std::int64_t m = i - (with_hose ? 2 : 1);
        const Nanoseconds period = 5 * s * (m / 2);
        return m % 2 == 0 ? RawGpioEdge{0, 2 * s + period, true} : RawGpioEdge{0, 4 * s + period, false};
    };
}

}  // namespace cave
