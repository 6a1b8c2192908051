#include "cave/record/sample_codec.hpp"

#include "cave/record/bytes.hpp"

namespace cave {

void encode_sample(const Sample& s, const DepthFramePool& pool, std::vector<std::uint8_t>& out) {
    out.clear();
    ByteWriter w(out);
    w.u8(s.device_time >= 0 ? 1 : 0);
    switch (s.kind) {
        case SampleKind::buttons: w.u32(s.data.buttons); break;
        case SampleKind::axes:
            w.u8(s.data.axes.count);
            for (int i = 0; i < s.data.axes.count && i < static_cast<int>(Sample::max_axes); ++i) w.f32(s.data.axes.value[i]);
            break;
        case SampleKind::vector:
            w.f32(s.data.vector.x);
            w.f32(s.data.vector.y);
            w.f32(s.data.vector.z);
            break;
        case SampleKind::ir_dots:
            w.u8(s.data.ir.count);
            for (int i = 0; i < s.data.ir.count && i < static_cast<int>(Sample::max_ir_dots); ++i) {
                w.f32(s.data.ir.dot[i].x);
                w.f32(s.data.ir.dot[i].y);
                w.f32(s.data.ir.dot[i].size);
            }
            break;
        case SampleKind::pose:
            for (float v : s.data.pose.position) w.f32(v);
            for (float v : s.data.pose.orientation) w.f32(v);
            w.f32(s.data.pose.confidence);
            break;
        case SampleKind::depth_frame: {
            const DepthFrame& f = pool.frame(s.data.depth);
            w.u32(f.width);
            w.u32(f.height);
            w.f32(f.intrinsics.fx);
            w.f32(f.intrinsics.fy);
            w.f32(f.intrinsics.cx);
            w.f32(f.intrinsics.cy);
            if (f.intrinsics.distorted()) {
                // Only a calibrated lens adds its five coefficients, so a pinhole camera's
                // frames keep the first layout byte for byte (and old recordings still read).
                for (float c : {f.intrinsics.k1, f.intrinsics.k2, f.intrinsics.p1, f.intrinsics.p2, f.intrinsics.k3}) w.f32(c);
            }
            const std::size_t at = out.size();
            out.resize(at + f.depth_mm.size() * 2);
            // Little-endian hosts (x86-64, arm64) store u16 as the format does.
            std::memcpy(out.data() + at, f.depth_mm.data(), f.depth_mm.size() * 2);
            break;
        }
        case SampleKind::gpio_event:
            w.u32(s.data.gpio.line);
            w.u8(s.data.gpio.rising);
            break;
        case SampleKind::raw_bytes: w.bytes(s.raw_bytes()); break;
    }
}

bool decode_sample(SampleKind kind, std::span<const std::uint8_t> payload, Sample& s, DepthFramePool& pool, std::string& error) {
    ByteReader r(payload);
    s.kind = kind;
    const bool has_device_time = r.u8() != 0;
    s.device_time = has_device_time ? 0 : -1;  // the caller puts the real device time (publish_time) in
    switch (kind) {
        case SampleKind::buttons: s.data.buttons = r.u32(); break;
        case SampleKind::axes: {
            const std::uint8_t n = r.u8();
            if (n > Sample::max_axes) {
                error = "axes: " + std::to_string(n) + " values, at most 8";
                return false;
            }
            s.data.axes.count = n;
            for (int i = 0; i < n; ++i) s.data.axes.value[i] = r.f32();
            break;
        }
        case SampleKind::vector:
            s.data.vector.x = r.f32();
            s.data.vector.y = r.f32();
            s.data.vector.z = r.f32();
            break;
        case SampleKind::ir_dots: {
            const std::uint8_t n = r.u8();
            if (n > Sample::max_ir_dots) {
                error = "ir_dots: " + std::to_string(n) + " dots, at most 4";
                return false;
            }
            s.data.ir.count = n;
            for (int i = 0; i < n; ++i) s.data.ir.dot[i] = {r.f32(), r.f32(), r.f32()};
            break;
        }
        case SampleKind::pose:
            for (float& v : s.data.pose.position) v = r.f32();
            for (float& v : s.data.pose.orientation) v = r.f32();
            s.data.pose.confidence = r.f32();
            break;
        case SampleKind::depth_frame: {
            const std::uint32_t w = r.u32(), h = r.u32();
            DepthIntrinsics k;
            k.fx = r.f32(), k.fy = r.f32(), k.cx = r.f32(), k.cy = r.f32();
            constexpr std::size_t lens_bytes = 5 * sizeof(float);
            const std::uint64_t depth_bytes = static_cast<std::uint64_t>(w) * h * 2;
            if (r.ok() && r.remaining() == depth_bytes + lens_bytes) k.k1 = r.f32(), k.k2 = r.f32(), k.p1 = r.f32(), k.p2 = r.f32(), k.k3 = r.f32();
            if (!r.ok() || depth_bytes != r.remaining()) {
                error = "depth_frame: " + std::to_string(w) + "x" + std::to_string(h) + " does not match the " + std::to_string(r.remaining()) +
                        " bytes of depth";
                return false;
            }
            const DepthFrameHandle handle = pool.acquire();
            if (!handle.valid()) {
                error = "depth_frame: no free frame in the pool";
                return false;
            }
            DepthFrame& f = pool.frame(handle);
            if (f.width != w || f.height != h) {
                pool.release(handle);
                error = "depth_frame: " + std::to_string(w) + "x" + std::to_string(h) + " frames, the pool holds " + std::to_string(f.width) + "x" +
                        std::to_string(f.height);
                return false;
            }
            f.intrinsics = k;
            std::memcpy(f.depth_mm.data(), r.rest().data(), f.depth_mm.size() * 2);
            s.data.depth = handle;
            return true;
        }
        case SampleKind::gpio_event:
            s.data.gpio.line = r.u32();
            s.data.gpio.rising = r.u8();
            break;
        case SampleKind::raw_bytes: {
            const auto rest = r.rest();
            if (rest.size() > Sample::max_raw_bytes) {
                error = "raw_bytes: " + std::to_string(rest.size()) + " bytes, at most 64";
                return false;
            }
            s.set_raw_bytes(rest);
            break;
        }
    }
    if (!r.at_end()) {
        error = std::string(to_string(kind)) + ": payload of " + std::to_string(payload.size()) + " bytes does not fit the layout";
        return false;
    }
    return true;
}

std::string sample_schema_text(SampleKind kind) {
    const std::string head = "cave-sample-v1 " + std::string(to_string(kind)) +
                             ": little-endian, no padding. u8 has_device_time (publish_time is the device clock when 1), then ";
    switch (kind) {
        case SampleKind::buttons: return head + "u32 mask (bit i: button i down)";
        case SampleKind::axes: return head + "u8 n (<= 8), f32 value[n]";
        case SampleKind::vector: return head + "f32 x, f32 y, f32 z";
        case SampleKind::ir_dots: return head + "u8 n (<= 4), n x (f32 x px, f32 y px, f32 size)";
        case SampleKind::pose: return head + "f32 position[3] (m), f32 orientation[4] (quaternion x y z w), f32 confidence";
        case SampleKind::depth_frame:
            return head +
                   "u32 width, u32 height, f32 fx, f32 fy, f32 cx, f32 cy (px), then only for a distorted lens f32 k1, k2, p1, p2, k3 "
                   "(Brown-Conrady, OpenCV's order; the payload is 20 bytes longer), u16 depth_mm[width*height] row-major from the top-left, 0 = no "
                   "reading";
        case SampleKind::gpio_event: return head + "u32 line, u8 rising (1 rising edge, 0 falling)";
        case SampleKind::raw_bytes: return head + "the transport bytes (a HID report: report id first), at most 64";
    }
    return head;
}

}  // namespace cave
