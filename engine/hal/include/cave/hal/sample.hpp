#pragma once
// What every device hands the simulation: a timestamped, sequenced, typed sample. Samples
// are small and trivially copyable so that the hub's queues move them without allocating;
// a depth frame travels as a handle into a DepthFramePool.
#include <cstdint>
#include <cstring>
#include <span>
#include <type_traits>

#include "cave/core/clock.hpp"

namespace cave {

enum class SampleKind : std::uint8_t {
    buttons,  // a bit mask of pressed buttons
    axes,  // up to 8 values in [-1, 1] (sticks, triggers) or raw units, per stream
    vector,  // "vec3": a 3-vector: acceleration (m/s^2 or g, per stream), angular rate, ...
    ir_dots,  // up to 4 tracked IR points in camera pixels (the Wii remote's camera)
    pose,  // a position (m) and orientation, with a confidence in [0, 1]
    depth_frame,  // a depth image (mm) with its intrinsics, in a pool
    gpio_event,  // a GPIO line edge
    raw_bytes,  // transport bytes as they came (a HID report), up to 64
};
inline constexpr int sample_kind_count = 8;
const char* to_string(SampleKind kind);
bool parse_sample_kind(const char* name, SampleKind& out);

struct IrDot {
    float x, y;  // pixels, 0..1023 x 0..767 on a Wii remote
    float size;  // blob size, 0 when the device does not report it
};

struct DepthFrameHandle {
    std::uint32_t index = ~0u;  // slot in the pool
    bool valid() const { return index != ~0u; }
};

struct Sample {
    static constexpr std::size_t max_axes = 8, max_ir_dots = 4, max_raw_bytes = 64;

    // Every byte of `data` zero, whichever member a device fills: a union's `{}` zeroes only
    // its first member (GCC happens to clear the rest, Clang does not), and the input digest
    // and the recordings take whole members -- a pose's unset orientation read as stack
    // garbage made a replay's digest depend on the thread count under Clang.
    Sample() { std::memset(static_cast<void*>(&data), 0, sizeof data); }  // after data{}: the union needs an initializer

    std::uint16_t stream = 0;  // the hub's stream index
    SampleKind kind = SampleKind::buttons;
    std::uint32_t sequence = 0;  // per stream, from 0, gap = lost samples
    Nanoseconds host_time = 0;  // host monotonic time at receipt
    Nanoseconds device_time = -1;  // the device's own clock where it has one, else -1
    union {
        std::uint32_t buttons;
        struct {
            std::uint8_t count;
            float value[max_axes];
        } axes;
        struct {
            float x, y, z;
        } vector;
        struct {
            std::uint8_t count;
            IrDot dot[max_ir_dots];
        } ir;
        struct {
            float position[3];
            float orientation[4];  // x, y, z, w
            float confidence;
        } pose;
        DepthFrameHandle depth;
        struct {
            std::uint32_t line;
            std::uint8_t rising;
        } gpio;
        struct {
            std::uint16_t size;
            std::uint8_t bytes[max_raw_bytes];
        } raw;
    } data{};

    std::span<const std::uint8_t> raw_bytes() const { return {data.raw.bytes, data.raw.size}; }
    void set_raw_bytes(std::span<const std::uint8_t> b) {
        data.raw.size = static_cast<std::uint16_t>(b.size() < max_raw_bytes ? b.size() : max_raw_bytes);
        if (data.raw.size > 0) std::memcpy(data.raw.bytes, b.data(), data.raw.size);  // an empty span's data() may be null
    }
};
static_assert(std::is_trivially_copyable_v<Sample>);

}  // namespace cave
