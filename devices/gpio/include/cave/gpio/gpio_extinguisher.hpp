#pragma once
// The extinguisher's GPIO sensors as a HAL device, "gpio.extinguisher": streams "lever",
// "pin" and (when configured) "hose", gpio_event samples with line = the configured
// offset and rising = 1 when the line became active (lever squeezed, pin pulled out,
// hose lifted), device_time = the first raw edge of the debounced transition.
#include <cstdint>
#include <functional>
#include <memory>

#include "cave/gpio/gpio_config.hpp"
#include "cave/hal/device.hpp"

namespace cave {

// The real chip through libgpiod 1.6: threaded, read() blocks in gpiod_line_event_wait_bulk
// at most `timeout` (less while a debounced edge is due). connect() opens the chip,
// requests both-edge events on the lines (with GPIOD_LINE_REQUEST_FLAG_ACTIVE_LOW where
// active_low, so the kernel reports logical levels) and reports lines already active;
// it fails with a message naming the chip (missing, permissions, busy line, ...).
// device_time is the kernel's event timestamp: CLOCK_MONOTONIC ns (CLOCK_REALTIME on
// kernels before 5.7, which the device notices and uses for its debounce clock).
std::unique_ptr<Device> make_gpio_extinguisher(const GpioConfig& config);

// The same device over a scripted timeline of raw, bouncing edges (2-6 chatter edges
// within 3 ms after each real transition, drawn from `seed`) fed through the same
// debounce and sample code: the safety pin pulled 1 s after connect, the hose (when
// configured) lifted at 1.5 s, the lever squeezed from 2 s to 4 s of every 5 s. Polled;
// device_time counts from connect, host_time is connect + when the edge settled (the
// last chatter edge + the debounce window), sequences per stream from 0.
std::unique_ptr<Device> make_simulated_gpio_extinguisher(std::uint64_t seed, const GpioConfig& config = {});

// The contacts a scripted trainee holds at a moment of the session: the lever squeezed,
// the pin out, the hose lifted.
struct ExtinguisherContacts {
    bool lever = false, pin = false, hose = false;
};
using ContactScript = std::function<ExtinguisherContacts(Nanoseconds now)>;
// The same device, its contacts asked of `script` at every read (closed loop: a scripted
// trainee that watches the game): each change becomes a real transition at that read's
// time, bouncing and debounced like the others.
std::unique_ptr<Device> make_scripted_gpio_extinguisher(std::uint64_t seed, const GpioConfig& config, ContactScript script);

}  // namespace cave
