#pragma once
// What the driver talks through: output reports out, input reports in, both with the
// report id first. The hidraw transport (hidapi) is one implementation, the simulated
// remote another; the driver cannot tell them apart.
#include <cstdint>
#include <span>
#include <string>

#include "cave/core/clock.hpp"

namespace cave::wiimote {

struct Received {
    int size = 0;  // > 0: a report; 0: nothing within the timeout; -1: the link is gone
    Nanoseconds time = -1;  // when it arrived, where the transport knows (simulation); -1: now
};

class Transport {
public:
    virtual ~Transport() = default;
    // Sends one output report. false (with why) when the link is gone.
    virtual bool write(std::span<const std::uint8_t> report, std::string& error) = 0;
    // One input report into `buffer`, waiting at most `timeout`.
    virtual Received read(std::span<std::uint8_t> buffer, Nanoseconds timeout, std::string& error) = 0;
    // Simulated transports run on the simulation clock: reports due up to `now` become readable.
    virtual void advance_to(Nanoseconds) {}
    virtual std::string describe() const = 0;
};

}  // namespace cave::wiimote
