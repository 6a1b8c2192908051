#pragma once
// What the extinguisher device makes of raw line edges, whoever reports them (the kernel
// through libgpiod, or the simulator's bouncing timeline): its streams, one debouncer per
// line, and the samples the accepted edges become. Both devices use this one class, so
// the simulator exercises the same path as the real chip.
#include <cstdint>
#include <span>
#include <vector>

#include "cave/core/function_ref.hpp"
#include "cave/gpio/debounce.hpp"
#include "cave/gpio/gpio_config.hpp"
#include "cave/hal/device.hpp"

namespace cave {

inline constexpr const char* gpio_extinguisher_id = "gpio.extinguisher";

class ExtinguisherLines {
public:
    explicit ExtinguisherLines(const GpioConfig& config);

    // "lever", "pin" and, when configured, "hose": gpio_event streams in this order.
    std::vector<StreamInfo> streams() const;
    const std::vector<GpioLineSpec>& lines() const { return lines_; }  // stream order
    std::size_t size() const { return lines_.size(); }
    int stream_of_offset(std::uint32_t offset) const;  // -1: not one of ours

    // The levels at connect (active, after the active-low inversion), one per line; lines
    // already active are reported at once (a pin pulled before the start is known).
    void reset(std::span<const bool> active, Nanoseconds t);
    // A raw edge on stream `stream`'s line at kernel time `t`; ignored for a bad index.
    void raw_edge(std::size_t stream, Nanoseconds t, bool active);
    // Accepts edges whose line has been quiet for the window by `now`.
    void flush(Nanoseconds now);
    // The earliest time flush() would accept a pending edge, or `none` when nothing is pending.
    static constexpr Nanoseconds none = INT64_MAX;
    Nanoseconds next_deadline() const;

    // Hands over the accepted edges in the order they settled (ties: stream order) as
    // gpio_event samples -- line = the offset, rising = became active, device_time = the
    // first raw edge -- with the time each settled; then forgets them.
    void take(FunctionRef<void(std::uint16_t stream, Sample& sample, Nanoseconds settled)> visit);

private:
    struct Accepted {
        std::uint16_t stream;
        DebouncedEdge edge;
    };
    void accept(std::size_t stream, const std::optional<DebouncedEdge>& edge);

    std::vector<GpioLineSpec> lines_;
    std::vector<LineDebouncer> debouncers_;
    std::vector<Accepted> ready_;
};

}  // namespace cave
