#pragma once
// The device interface of the HAL. A device has fixed streams (a Wii remote: buttons,
// accelerometer, IR dots, raw HID reports), a lifecycle the hub drives --
//   absent -> connecting -> streaming -> lost -> reconnecting -> streaming ...
// -- and a read() that delivers what arrived into a SampleSink. Real drivers block in
// read() and get a thread of their own; simulated and replayed devices are polled on the
// simulation thread, which keeps them deterministic.
#include <cstdint>
#include <string>
#include <vector>

#include "cave/core/clock.hpp"
#include "cave/hal/depth_frame_pool.hpp"
#include "cave/hal/sample.hpp"

namespace cave {

struct StreamInfo {
    std::string name;  // e.g. "accel"; the channel is "<device id>/<name>"
    SampleKind kind = SampleKind::buttons;
    double rate_hz = 0;  // nominal; 0 for event streams
    std::string unit;  // e.g. "m/s^2", "mm", "px"; empty when unitless
    // Names of the stream's elements, so input bindings can say "wiimote.0.button.B":
    // bits of a buttons stream, values of an axes stream, x/y/z of a vector stream.
    std::vector<std::string> elements;
    // What bindings call the stream ("button" for "buttons"); "-" means bindings name the
    // elements right after the device ("keyboard.W", "mouse.dx"). Empty: the stream's name.
    std::string alias;
    bool relative = false;  // values are deltas (mouse motion), summed per step
};

enum class DeviceState : std::uint8_t { absent, connecting, streaming, lost, reconnecting, stopped };
const char* to_string(DeviceState s);

// Where a device's samples go. The sink fills in the stream index and kind, and for
// emit() the host receipt time and the per-stream sequence number.
class SampleSink {
public:
    virtual ~SampleSink() = default;
    virtual void emit(std::uint16_t local_stream, Sample& s) = 0;
    // A replayed sample keeps its recorded host time and sequence number.
    virtual void emit_recorded(std::uint16_t local_stream, Sample& s) = 0;
    virtual DepthFramePool& depth_pool() = 0;
    virtual void count_dropped(std::uint64_t n) = 0;  // lost before a sample existed (no free depth frame)
};

enum class ReadStatus { ok, lost, finished };

struct ReadResult {
    ReadStatus status = ReadStatus::ok;
    std::string error;  // for lost: why, as the user should read it
};

class Device {
public:
    virtual ~Device() = default;
    virtual std::string id() const = 0;  // "wiimote.0", "kinect.0", "gpio.extinguisher"
    virtual std::vector<StreamInfo> streams() const = 0;
    // Tries to open the device; false with a reason when it is not there (yet).
    virtual bool connect(std::string& error) = 0;
    // Delivers what arrived up to `now`. Threaded devices may block up to `timeout`.
    virtual ReadResult read(SampleSink& sink, Nanoseconds now, Nanoseconds timeout) = 0;
    virtual void disconnect() = 0;
    virtual bool threaded() const { return true; }
};

}  // namespace cave
