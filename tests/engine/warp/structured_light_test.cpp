// Gray-code structured light: the patterns, decoded from photographs that are the patterns
// themselves (a camera that sees the projector's pixels one to one), the warp of such a
// camera the identity; stripes' edges decoding to a neighbour, never further.
#include <gtest/gtest.h>

#include <cmath>

#include "cave/warp/structured_light.hpp"

namespace cave {

TEST(StructuredLight, PatternsDecodeToEveryPixelsOwnColumnAndRow) {
    const GrayCodeSet set = gray_code_set(40, 24);
    EXPECT_EQ(set.column_bits, 6u);
    EXPECT_EQ(set.row_bits, 5u);
    EXPECT_EQ(set.count(), 2u + 2u * 11u);
    std::vector<ImageRgba8> photos;
    for (std::size_t i = 0; i < set.count(); ++i) photos.push_back(gray_code_pattern(set, i));
    // Neighbouring columns differ in one pattern (a Gray code).
    int changes = 0;
    for (std::size_t i = 2; i < 2 + 2 * set.column_bits; i += 2) changes += photos[i].at(17, 3)[0] != photos[i].at(18, 3)[0];
    EXPECT_EQ(changes, 1);
    const DecodedMap m = decode_gray_code(set, photos);
    for (std::uint32_t y = 0; y < 24; ++y)
        for (std::uint32_t x = 0; x < 40; ++x) {
            ASSERT_EQ(m.column[y * 40 + x], static_cast<int>(x));
            ASSERT_EQ(m.row[y * 40 + x], static_cast<int>(y));
        }
    // Dark where white and black do not differ.
    photos[0] = photos[1];
    const DecodedMap dark = decode_gray_code(set, photos);
    EXPECT_FALSE(dark.lit(0));
    EXPECT_THROW((void)decode_gray_code(set, std::span(photos).first(3)), std::invalid_argument);
}

TEST(StructuredLight, TheWarpOfAOneToOneCameraIsTheIdentity) {
    const GrayCodeSet set = gray_code_set(64, 48);
    std::vector<ImageRgba8> photos;
    for (std::size_t i = 0; i < set.count(); ++i) photos.push_back(gray_code_pattern(set, i));
    const DecodedMap m = decode_gray_code(set, photos);
    const DecodedMap maps[] = {m};
    const CameraRect all = covered_rect(maps);
    EXPECT_FLOAT_EQ(all.x, 1.0f) << "one pixel in from the lit area's edge";
    EXPECT_FLOAT_EQ(all.width, 62.0f);
    const CameraRect content{0, 0, 64, 48};
    const WarpMap w = warp_from_gray_code(m, set, content, 9, 7);
    for (std::uint32_t j = 0; j < 7; ++j)
        for (std::uint32_t i = 0; i < 9; ++i) {
            const vec2 uv = w.points[j * 9 + i];
            EXPECT_NEAR(uv.x, static_cast<float>(i) / 8.0f, 1e-4f) << i << "," << j;
            EXPECT_NEAR(uv.y, static_cast<float>(j) / 6.0f, 1e-4f) << i << "," << j;
        }
    // One projector: its blend is all light.
    const BlendMask b = blend_from_gray_code(maps, 0, w, content);
    for (float v : b.weights) EXPECT_FLOAT_EQ(v, 1.0f);
}

}  // namespace cave
