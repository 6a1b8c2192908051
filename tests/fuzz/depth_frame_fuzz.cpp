// libFuzzer: arbitrary bytes as a depth frame (tools/fuzz). The first bytes pick the format,
// the size (small, so the detector runs on every input) and the intrinsics (a distorted lens
// too); the rest is the
// frame, decoded and, when it decodes, searched for heads by the tracker.
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "cave/depth/head_tracker.hpp"
#include "cave/depth/pixel_formats.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    if (size < 6) return 0;
    const auto format = static_cast<cave::DepthPixelFormat>(data[0] % 4);
    const std::uint32_t width = 1u + data[1] % 96u, height = 1u + data[2] % 72u;
    cave::DepthIntrinsics k{static_cast<float>(data[3]) + 0.5f, static_cast<float>(data[4]) + 0.5f, static_cast<float>(width) / 2.0f,
                            static_cast<float>(data[5] % 80)};
    if (data[0] & 0x20) {  // a distorted lens, from mild to absurd
        k.k1 = static_cast<float>(static_cast<int>(data[4]) - 128) / 100.0f;
        k.k2 = static_cast<float>(static_cast<int>(data[3]) - 128) / 50.0f;
        k.p1 = static_cast<float>(static_cast<int>(data[5]) - 128) / 1000.0f;
    }
    const std::span<const std::uint8_t> bytes(data + 6, size - 6);
    std::vector<std::uint16_t> mm(static_cast<std::size_t>(width) * height);
    cave::DepthDecodeOptions options;
    options.stride_bytes = data[1] & 0x80 ? cave::packed_row_bytes(format, width) + (data[2] & 7u) : 0;
    const cave::DepthDecodeResult r = cave::decode_depth(format, bytes, width, height, mm, options);
    if (!r.ok) return 0;
    cave::HeadTracker tracker;
    const cave::DepthImage image{mm, width, height, k};
    if (data[0] & 0x10) tracker.learn_background(image);
    tracker.update(image, 0.0);
    tracker.update(image, 1.0 / 30.0);
    tracker.update_without_frame(3.0);
    return 0;
}
