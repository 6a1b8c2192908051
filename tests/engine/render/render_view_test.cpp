#include "cave/render/render_view.hpp"

#include <gtest/gtest.h>

#include "cave/render/image.hpp"
#include "cave/render/vk.hpp"
#include "test_paths.hpp"

namespace cave {

TEST(RenderView, VulkanClipFlipsYAndOptionallyX) {
    RenderView v;
    v.projection = glm::perspectiveRH_ZO(glm::radians(90.0f), 1.0f, 0.1f, 10.0f);
    const vec4 up_right = vulkan_clip_from_view(v) * vec4(1, 1, -1, 1);
    EXPECT_GT(up_right.x / up_right.w, 0.0f);
    EXPECT_LT(up_right.y / up_right.w, 0.0f);  // up in the world is towards row 0 in Vulkan
    v.flip_x = true;
    const vec4 mirrored = vulkan_clip_from_view(v) * vec4(1, 1, -1, 1);
    EXPECT_LT(mirrored.x / mirrored.w, 0.0f);
}

TEST(RenderView, FrameBoundsSeesTheWholeBox) {
    Aabb box;
    box.add(vec3(-1, -2, -3));
    box.add(vec3(4, 5, 6));
    const RenderView v = frame_bounds(box, glm::radians(45.0f), 4.0f / 3.0f, {0, 0, 400, 300});
    const mat4 clip = vulkan_clip_from_view(v) * v.view;
    for (int i = 0; i < 8; ++i) {
        const vec3 corner((i & 1) ? 4 : -1, (i & 2) ? 5 : -2, (i & 4) ? 6 : -3);
        const vec4 c = clip * vec4(corner, 1.0f);
        ASSERT_GT(c.w, 0.0f);
        EXPECT_LE(std::abs(c.x / c.w), 1.0f) << i;
        EXPECT_LE(std::abs(c.y / c.w), 1.0f) << i;
        EXPECT_GE(c.z / c.w, 0.0f) << i;
        EXPECT_LE(c.z / c.w, 1.0f) << i;
    }
}

TEST(Image, PngRoundTripAndComparison) {
    ImageRgba8 a;
    a.width = 4;
    a.height = 3;
    a.pixels.resize(48);
    for (std::size_t i = 0; i < a.pixels.size(); ++i) a.pixels[i] = static_cast<std::uint8_t>(i * 5);
    const auto path = test::output_dir("image_roundtrip") / "a.png";
    write_png(path, a);
    const ImageRgba8 b = read_png(path);
    EXPECT_EQ(b.width, 4u);
    EXPECT_EQ(b.pixels, a.pixels);
    ImageRgba8 c = a;
    c.pixels[0] += 3;
    const ImageDifference d = compare_images(a, c, 2);
    EXPECT_TRUE(d.same_size);
    EXPECT_EQ(d.max_channel_difference, 3);
    EXPECT_NEAR(d.fraction_within, 11.0 / 12.0, 1e-9);
    EXPECT_THROW(read_png(path.parent_path() / "missing.png"), RenderError);
}

}  // namespace cave
