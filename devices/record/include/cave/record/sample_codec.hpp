#pragma once
// The payload of a recorded sample (MCAP message encoding "cave-sample-v1"): the
// sample's kind-specific data, little-endian, no padding. The message's log_time is the
// host receipt time, publish_time the device time (-1 stored as the host time, with
// has_device_time 0 in the payload's first byte). Layouts (after that byte):
//   buttons      u32 mask
//   axes         u8 n, f32[n]                  (n <= 8)
//   vec3         f32 x, y, z
//   ir_dots      u8 n, n x (f32 x, f32 y, f32 size)   (n <= 4)
//   pose         f32 position[3], f32 orientation[4] (x y z w), f32 confidence
//   depth_frame  u32 width, u32 height, f32 fx, fy, cx, cy, [f32 k1, k2, p1, p2, k3],
//                u16 depth_mm[width*height]   (the lens only when it is distorted)
//   gpio_event   u32 line, u8 rising
//   raw_bytes    the bytes (<= 64)
#include <string>
#include <vector>

#include "cave/hal/depth_frame_pool.hpp"
#include "cave/hal/sample.hpp"

namespace cave {

inline constexpr const char* sample_encoding = "cave-sample-v1";

void encode_sample(const Sample& s, const DepthFramePool& pool, std::vector<std::uint8_t>& out);

// Fills `s` (kind, device time, payload) from a payload; depth frames go into a frame
// acquired from `pool`. False with `error` set when the payload does not fit the kind.
bool decode_sample(SampleKind kind, std::span<const std::uint8_t> payload, Sample& s, DepthFramePool& pool, std::string& error);

// The schema text stored with each channel: the layout above for one kind.
std::string sample_schema_text(SampleKind kind);

}  // namespace cave
