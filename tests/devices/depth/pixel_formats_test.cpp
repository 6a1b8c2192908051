// Depth pixel formats against hand-made byte buffers: Y10B's bit order, little-endian
// 16-bit with units, row strides, and bad buffers (wrong size, truncated, all zeros).
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "cave/depth/pixel_formats.hpp"

using namespace cave;

TEST(DepthPixelFormats, NamesRoundTrip) {
    for (DepthPixelFormat f : {DepthPixelFormat::u16mm, DepthPixelFormat::z16, DepthPixelFormat::y16, DepthPixelFormat::y10b})
        EXPECT_EQ(parse_depth_pixel_format(to_string(f)), f);
    EXPECT_FALSE(parse_depth_pixel_format("Y10B").has_value());  // names are lower case, as the CLI takes them
    EXPECT_EQ(packed_row_bytes(DepthPixelFormat::y10b, 640), 800u);
    EXPECT_EQ(packed_row_bytes(DepthPixelFormat::z16, 640), 1280u);
}

TEST(DepthPixelFormats, Y10bIsBigEndianBitPacked) {
    // Pixels 0x3FF, 0x000, 0x2AA, 0x155: bits 1111111111 0000000000 1010101010 0101010101
    // -> 11111111 11000000 00001010 10101001 01010101.
    const std::vector<std::uint8_t> bytes{0xFF, 0xC0, 0x0A, 0xA9, 0x55};
    std::uint16_t out[4];
    unpack_y10b_row(bytes.data(), 4, out);
    EXPECT_EQ(out[0], 0x3FF);
    EXPECT_EQ(out[1], 0x000);
    EXPECT_EQ(out[2], 0x2AA);
    EXPECT_EQ(out[3], 0x155);

    // 1, 2, 3, 512: 0000000001 0000000010 0000000011 1000000000
    // = 00000000 01000000 00100000 00111000 00000000.
    const std::vector<std::uint8_t> b2{0x00, 0x40, 0x20, 0x0E, 0x00};
    std::uint16_t o2[4];
    unpack_y10b_row(b2.data(), 4, o2);
    EXPECT_EQ(o2[0], 1);
    EXPECT_EQ(o2[1], 2);
    EXPECT_EQ(o2[2], 3);
    EXPECT_EQ(o2[3], 512);
}

TEST(DepthPixelFormats, Y10bWidthNotAMultipleOfFour) {
    // 6 pixels = 60 bits in 8 bytes: 0x3FF x 6 then padding zeros.
    const std::vector<std::uint8_t> bytes{0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xF0};
    std::uint16_t out[6];
    unpack_y10b_row(bytes.data(), 6, out);
    for (std::uint16_t v : out) EXPECT_EQ(v, 0x3FF);
    EXPECT_EQ(packed_row_bytes(DepthPixelFormat::y10b, 6), 8u);
}

TEST(DepthPixelFormats, KinectDisparityFit) {
    // The OpenKinect fit: ~0.31 m at disparity 0, growing with the disparity, no reading at
    // 2047 and past the fit's pole (raw ~1093), nothing beyond the range limit.
    EXPECT_NEAR(kinect_disparity_to_mm(0), 1000.0 * 0.1236 * std::tan(1.1863), 0.6);
    std::uint16_t previous = 0;
    for (std::uint32_t raw = 0; raw < 1080; raw += 10) {
        const std::uint16_t mm = kinect_disparity_to_mm(raw);
        if (mm == 0) break;
        EXPECT_GT(mm, previous) << raw;
        previous = mm;
    }
    EXPECT_GT(previous, 5000);  // the useful range reaches past 5 m before the limit
    EXPECT_EQ(kinect_disparity_to_mm(1100), 0);
    EXPECT_EQ(kinect_disparity_to_mm(2047), 0);
    // Against the other published fit (Nicolas Burrus's, z = 1 / (3.3309495161 -
    // 0.0030711016 raw) m) over the CAVE's range, 0.5-3.5 m: within 6 %.
    for (std::uint32_t raw = 450; raw <= 1000; raw += 25) {
        const double burrus_mm = 1000.0 / (3.3309495161 - 0.0030711016 * raw);
        EXPECT_NEAR(kinect_disparity_to_mm(raw), burrus_mm, 0.06 * burrus_mm) << raw;
    }
}

TEST(DepthPixelFormats, Y10bFrameThroughTheFit) {
    // 4x1: value 420 (raw11 841), 1023 (no reading), 0, 485 (raw11 971).
    // 0110100100 1111111111 0000000000 0111100101
    // = 01101001 00111111 11110000 00000001 11100101
    const std::vector<std::uint8_t> bytes{0x69, 0x3F, 0xF0, 0x01, 0xE5};
    std::vector<std::uint16_t> mm(4);
    const DepthDecodeResult r = decode_depth(DepthPixelFormat::y10b, bytes, 4, 1, mm);
    ASSERT_TRUE(r.ok) << r.error;
    EXPECT_EQ(mm[0], kinect_disparity_to_mm(841));
    EXPECT_EQ(mm[1], 0);
    EXPECT_EQ(mm[2], kinect_disparity_to_mm(1));
    EXPECT_EQ(mm[3], kinect_disparity_to_mm(971));
    EXPECT_EQ(r.valid_pixels, 3u);
}

TEST(DepthPixelFormats, SixteenBitLittleEndianWithUnits) {
    const std::vector<std::uint8_t> bytes{0xE8, 0x03, 0x00, 0x00, 0x10, 0x27, 0xFF, 0xFF};  // 1000, 0, 10000, 65535
    std::vector<std::uint16_t> mm(4);
    ASSERT_TRUE(decode_depth(DepthPixelFormat::u16mm, bytes, 4, 1, mm).ok);
    EXPECT_EQ(mm, (std::vector<std::uint16_t>{1000, 0, 10000, 65535}));
    DepthDecodeOptions hundred_um;
    hundred_um.units_mm = 0.1;  // OpenNI2's DEPTH_100_UM
    ASSERT_TRUE(decode_depth(DepthPixelFormat::z16, bytes, 4, 1, mm, hundred_um).ok);
    EXPECT_EQ(mm, (std::vector<std::uint16_t>{100, 0, 1000, 6554}));
    DepthDecodeOptions ten_mm;
    ten_mm.units_mm = 10.0;
    ASSERT_TRUE(decode_depth(DepthPixelFormat::y16, bytes, 4, 1, mm, ten_mm).ok);
    EXPECT_EQ(mm, (std::vector<std::uint16_t>{10000, 0, 0, 0}));  // beyond 65535 mm: no reading, never wrapped
}

TEST(DepthPixelFormats, RowStrideSkipsPadding) {
    // 2x2 z16 with 6-byte rows (2 bytes of padding); the last row may stop at its pixels.
    const std::vector<std::uint8_t> bytes{1, 0, 2, 0, 0xAA, 0xAA, 3, 0, 4, 0};
    std::vector<std::uint16_t> mm(4);
    DepthDecodeOptions o;
    o.stride_bytes = 6;
    const DepthDecodeResult r = decode_depth(DepthPixelFormat::z16, bytes, 2, 2, mm, o);
    ASSERT_TRUE(r.ok) << r.error;
    EXPECT_EQ(mm, (std::vector<std::uint16_t>{1, 2, 3, 4}));
}

TEST(DepthPixelFormats, BadBuffersAreErrorsThatSayWhy) {
    std::vector<std::uint16_t> mm(640 * 480, 7);
    const std::vector<std::uint8_t> truncated(614399);
    DepthDecodeResult r = decode_depth(DepthPixelFormat::u16mm, truncated, 640, 480, mm);
    EXPECT_FALSE(r.ok);
    EXPECT_NE(r.error.find("614400 bytes, got 614399 (truncated)"), std::string::npos) << r.error;
    EXPECT_EQ(mm[0], 7);  // nothing written

    const std::vector<std::uint8_t> too_big(614401);
    r = decode_depth(DepthPixelFormat::u16mm, too_big, 640, 480, mm);
    EXPECT_FALSE(r.ok);
    EXPECT_NE(r.error.find("got 614401"), std::string::npos) << r.error;

    // A y10b frame given as 16-bit: the size names the format.
    const std::vector<std::uint8_t> y10b_sized(640 * 480 * 10 / 8);
    r = decode_depth(DepthPixelFormat::z16, y10b_sized, 640, 480, mm);
    EXPECT_FALSE(r.ok);
    EXPECT_NE(r.error.find("640x480 z16"), std::string::npos) << r.error;

    std::vector<std::uint16_t> small(10);
    EXPECT_FALSE(decode_depth(DepthPixelFormat::u16mm, std::vector<std::uint8_t>(614400), 640, 480, small).ok);
    EXPECT_FALSE(decode_depth(DepthPixelFormat::u16mm, {}, 0, 480, small).ok);
    DepthDecodeOptions short_stride;
    short_stride.stride_bytes = 100;
    EXPECT_FALSE(decode_depth(DepthPixelFormat::u16mm, std::vector<std::uint8_t>(614400), 640, 480, mm, short_stride).ok);

    // All zeros (a covered lens, a dark scene) decodes, and says it holds nothing.
    r = decode_depth(DepthPixelFormat::u16mm, std::vector<std::uint8_t>(614400), 640, 480, mm);
    EXPECT_TRUE(r.ok);
    EXPECT_EQ(r.valid_pixels, 0u);
}
