#pragma once
// Depth pixel formats as cameras deliver them, decoded into millimetres.
//
//   u16mm  little-endian uint16 millimetres (OpenNI2's DEPTH_1_MM, the Skeltrack files)
//   z16    little-endian uint16 in depth units (RealSense-class cameras; 1 mm by default,
//          units_mm = 0.1 for OpenNI2's DEPTH_100_UM)
//   y16    little-endian uint16 grey, read as depth units like z16 (cameras that expose
//          depth as a 16-bit grey image)
//   y10b   V4L2_PIX_FMT_Y10BPACK: 10 bits per pixel, bit-packed, big-endian bit order (4
//          pixels in 5 bytes) -- what the kernel's gspca_kinect gives for a Kinect v1's
//          depth. The values are the Kinect's raw disparity, converted to millimetres by
//          the OpenKinect fit (below); 1023 (all ones) means no reading.
//
// 0 millimetres means "no reading" everywhere, as in DepthFrame.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>

namespace cave {

enum class DepthPixelFormat : std::uint8_t { u16mm, z16, y16, y10b };
const char* to_string(DepthPixelFormat f);
std::optional<DepthPixelFormat> parse_depth_pixel_format(std::string_view name);
std::string depth_pixel_format_names();  // "u16mm, z16, y16, y10b", for messages

// Bytes of one packed row (no padding): 2 per pixel, or 10 bits per pixel for y10b (a
// width that is not a multiple of 4 rounds the row up to whole bytes).
std::size_t packed_row_bytes(DepthPixelFormat f, std::uint32_t width);

// The Kinect v1's disparity-to-distance fit (OpenKinect, after Stéphane Magnenat):
//   z = k1 * tan(raw11 / k2 + k3) metres, raw11 the 11-bit disparity.
// The 10-bit packed stream carries the 11-bit disparity without its lowest bit, so a y10b
// value v is raw11 = 2 v + 1 (the middle of the two values it stands for).
struct KinectDisparityFit {
    double k1 = 0.1236, k2 = 2842.5, k3 = 1.1863;
    double max_range_mm = 10000.0;  // readings beyond are dropped (the fit diverges near its pole)
};
// Millimetres for an 11-bit raw disparity, 0 for no reading (2047) or out of range.
std::uint16_t kinect_disparity_to_mm(std::uint32_t raw11, const KinectDisparityFit& fit = {});

struct DepthDecodeOptions {
    double units_mm = 1.0;  // z16 / y16: millimetres per unit
    std::size_t stride_bytes = 0;  // bytes from one row to the next (V4L2 bytesperline); 0 = packed
    KinectDisparityFit disparity;  // y10b
};

struct DepthDecodeResult {
    bool ok = false;
    std::string error;  // why not, naming the sizes involved
    std::uint32_t valid_pixels = 0;  // pixels with a reading; 0 = an all-zero (dark, covered) frame
};

// Decodes width x height pixels from `bytes` into `out_mm` (width * height values). A
// wrong or truncated buffer is an error that says what was expected; nothing is written.
DepthDecodeResult decode_depth(DepthPixelFormat format, std::span<const std::uint8_t> bytes, std::uint32_t width, std::uint32_t height,
                               std::span<std::uint16_t> out_mm, const DepthDecodeOptions& options = {});

// One row of Y10B into 10-bit values (0..1023).
void unpack_y10b_row(const std::uint8_t* packed, std::uint32_t width, std::uint16_t* out);

}  // namespace cave
