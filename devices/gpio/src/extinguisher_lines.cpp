#include "cave/gpio/extinguisher_lines.hpp"

#include <algorithm>

namespace cave {

ExtinguisherLines::ExtinguisherLines(const GpioConfig& config) : lines_(gpio_lines(config)) {
    debouncers_.assign(lines_.size(), LineDebouncer(config.debounce));
}

std::vector<StreamInfo> ExtinguisherLines::streams() const {
    std::vector<StreamInfo> out;
    for (const GpioLineSpec& line : lines_) out.push_back({line.name, SampleKind::gpio_event, 0.0, ""});
    return out;
}

int ExtinguisherLines::stream_of_offset(std::uint32_t offset) const {
    for (std::size_t i = 0; i < lines_.size(); ++i)
        if (lines_[i].offset == offset) return static_cast<int>(i);
    return -1;
}

void ExtinguisherLines::reset(std::span<const bool> active, Nanoseconds t) {
    ready_.clear();
    for (std::size_t i = 0; i < debouncers_.size(); ++i) {
        const bool level = i < active.size() && active[i];
        debouncers_[i].reset(level);
        if (level) ready_.push_back({static_cast<std::uint16_t>(i), {t, t, true}});
    }
}

void ExtinguisherLines::accept(std::size_t stream, const std::optional<DebouncedEdge>& edge) {
    if (edge) ready_.push_back({static_cast<std::uint16_t>(stream), *edge});
}

void ExtinguisherLines::raw_edge(std::size_t stream, Nanoseconds t, bool active) {
    if (stream < debouncers_.size()) accept(stream, debouncers_[stream].push(t, active));
}

void ExtinguisherLines::flush(Nanoseconds now) {
    for (std::size_t i = 0; i < debouncers_.size(); ++i) accept(i, debouncers_[i].poll(now));
}

Nanoseconds ExtinguisherLines::next_deadline() const {
    Nanoseconds next = none;
    for (const LineDebouncer& d : debouncers_)
        if (d.pending()) next = std::min(next, d.deadline());
    return next;
}

void ExtinguisherLines::take(FunctionRef<void(std::uint16_t, Sample&, Nanoseconds)> visit) {
    std::stable_sort(ready_.begin(), ready_.end(), [](const Accepted& a, const Accepted& b) {
        return a.edge.settled != b.edge.settled ? a.edge.settled < b.edge.settled : a.stream < b.stream;
    });
    for (const Accepted& a : ready_) {
        Sample s;
        s.kind = SampleKind::gpio_event;
        s.device_time = a.edge.time;
        s.data.gpio.line = lines_[a.stream].offset;
        s.data.gpio.rising = a.edge.active ? 1 : 0;
        visit(a.stream, s, a.edge.settled);
    }
    ready_.clear();
}

}  // namespace cave
