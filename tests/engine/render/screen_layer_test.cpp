// The screen layer: 2D triangles in the image's pixels over every view, each draw clipped
// to its rectangle, coloured in sRGB and multiplied by its texture.
#include <gtest/gtest.h>

#include "cave/render/context.hpp"
#include "cave/render/offscreen.hpp"

namespace cave {

namespace {

class ScreenLayerTest : public ::testing::Test {
protected:
    GpuContext gpu_{GpuOptions{"", true, {}, false}};
    AssetStore assets_;
    void TearDown() override { EXPECT_EQ(gpu_.validation_errors(), 0u) << gpu_.last_validation_error(); }
};

constexpr std::uint32_t rgba(std::uint8_t r, std::uint8_t g, std::uint8_t b, std::uint8_t a) {
    return std::uint32_t{r} | std::uint32_t{g} << 8 | std::uint32_t{b} << 16 | std::uint32_t{a} << 24;
}

// A rectangle as two triangles, appended to `layer` as one draw.
void add_rect(ScreenLayer& layer, vec2 min, vec2 max, std::uint32_t color, glm::ivec4 clip, TextureHandle texture = {}) {
    const auto base = static_cast<std::uint32_t>(layer.vertices.size());
    layer.vertices.push_back({min, {0, 0}, color});
    layer.vertices.push_back({{max.x, min.y}, {1, 0}, color});
    layer.vertices.push_back({max, {1, 1}, color});
    layer.vertices.push_back({{min.x, max.y}, {0, 1}, color});
    ScreenDraw d;
    d.clip = clip;
    d.texture = texture;
    d.first_index = static_cast<std::uint32_t>(layer.indices.size());
    d.index_count = 6;
    for (std::uint32_t i : {0u, 1u, 2u, 0u, 2u, 3u}) layer.indices.push_back(base + i);
    layer.draws.push_back(d);
}

}  // namespace

TEST_F(ScreenLayerTest, RectanglesLandOnTheirPixelsClippedAndBlended) {
    Renderer renderer(gpu_, assets_, VK_FORMAT_R8G8B8A8_SRGB, 1);
    OffscreenTarget target(gpu_, renderer, 64, 48);
    DrawList draws;
    // Opaque red over the left half of the image, clipped to its top 24 rows.
    add_rect(draws.screen, {0, 0}, {32, 48}, rgba(255, 0, 0, 255), {0, 0, 64, 24});
    // Half-transparent white over a red corner: blended in linear light, stored as sRGB.
    add_rect(draws.screen, {16, 0}, {48, 8}, rgba(255, 255, 255, 128), {0, 0, 64, 48});
    // A clip rectangle reaching outside the image draws only what is inside.
    add_rect(draws.screen, {56, 40}, {80, 60}, rgba(0, 0, 255, 255), {50, 30, 200, 200});
    const ImageRgba8 image = target.render(draws, {});
    const auto pixel = [&](std::uint32_t x, std::uint32_t y) {
        const std::uint8_t* p = image.at(x, y);
        return glm::ivec4(p[0], p[1], p[2], p[3]);
    };
    EXPECT_EQ(pixel(4, 20), glm::ivec4(255, 0, 0, 255));
    EXPECT_EQ(pixel(4, 30), glm::ivec4(0, 0, 0, 255)) << "below the first draw's clip";
    EXPECT_EQ(pixel(40, 20), glm::ivec4(0, 0, 0, 255)) << "right of the rectangle";
    EXPECT_EQ(pixel(60, 44), glm::ivec4(0, 0, 255, 255));
    // Over red: (1, 0, 0) and white at alpha 128/255 give linear (1, 0.502, 0.502): sRGB 188.
    const glm::ivec4 over_red = pixel(20, 4);
    EXPECT_EQ(over_red.r, 255);
    EXPECT_NEAR(over_red.g, 188, 2);
    EXPECT_NEAR(pixel(40, 4).g, 188, 2) << "over black";
}

TEST_F(ScreenLayerTest, ADrawSamplesItsTexture) {
    Texture t;
    t.name = "half";
    t.width = 4;
    t.height = 1;
    t.rgba = {255, 255, 255, 255, 255, 255, 255, 255, 255, 255, 255, 0, 255, 255, 255, 0};  // left half opaque, right half transparent
    const TextureHandle texture = assets_.add(std::move(t));
    Renderer renderer(gpu_, assets_, VK_FORMAT_R8G8B8A8_SRGB, 1);
    OffscreenTarget target(gpu_, renderer, 32, 16);
    DrawList draws;
    add_rect(draws.screen, {0, 0}, {32, 16}, rgba(0, 255, 0, 255), {0, 0, 32, 16}, texture);
    const ImageRgba8 image = target.render(draws, {});
    EXPECT_EQ(image.at(8, 8)[1], 255);  // between the two opaque texels' centres
    EXPECT_EQ(image.at(24, 8)[1], 0);  // between the transparent ones
}

}  // namespace cave
