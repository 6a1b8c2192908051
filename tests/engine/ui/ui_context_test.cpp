// Dear ImGui through the engine: text drawn into the screen layer and rendered by the
// renderer on lavapipe, at the sizes a 1280 x 720 HUD needs.
#include <gtest/gtest.h>

#include "cave/render/context.hpp"
#include "cave/render/offscreen.hpp"
#include "cave/ui/ui_context.hpp"
#include "test_paths.hpp"

namespace cave {

namespace {

// The rows and columns of `image` holding pixels brighter than `threshold` (any channel).
struct InkBox {
    int x0 = 1 << 30, y0 = 1 << 30, x1 = -1, y1 = -1;
    bool empty() const { return x1 < 0; }
};
InkBox ink(const ImageRgba8& image, int threshold = 128) {
    InkBox box;
    for (std::uint32_t y = 0; y < image.height; ++y)
        for (std::uint32_t x = 0; x < image.width; ++x) {
            const std::uint8_t* p = image.at(x, y);
            if (std::max({p[0], p[1], p[2]}) <= threshold) continue;
            box.x0 = std::min(box.x0, int(x)), box.y0 = std::min(box.y0, int(y));
            box.x1 = std::max(box.x1, int(x)), box.y1 = std::max(box.y1, int(y));
        }
    return box;
}

}  // namespace

TEST(UiContext, TextIsDrawnWhereImGuiPutsItAndCapitalsAreTwentyPixelsHigh) {
    GpuContext gpu{GpuOptions{"", true, {}, false}};
    AssetStore assets;
    UiContext ui(assets);
    EXPECT_EQ(ui.font_warning(), "") << "fonts-dejavu-core is in tools/packages.txt";
    ASSERT_TRUE(ui.atlas().valid());
    Renderer renderer(gpu, assets, VK_FORMAT_R8G8B8A8_SRGB, 1);
    OffscreenTarget target(gpu, renderer, 1280, 720);
    DrawList draws;
    ui.begin_frame({1280, 720}, 1.0f / 60.0f);
    ImGui::GetForegroundDrawList()->AddText(ImVec2(100, 200), IM_COL32(255, 255, 255, 255), "HEE");
    ui.end_frame(draws.screen);
    ASSERT_FALSE(draws.screen.empty());
    const ImageRgba8 image = target.render(draws, {});
    write_png(test::output_dir("ui_context") / "text.png", image);
    const InkBox box = ink(image);
    ASSERT_FALSE(box.empty()) << "no text drawn";
    EXPECT_GE(box.x0, 100);
    EXPECT_LT(box.x0, 106);
    EXPECT_GE(box.y0, 200);
    EXPECT_GE(box.y1 - box.y0 + 1, 20) << "capitals at least 20 px high in a 720-px image";
    EXPECT_LE(box.y1 - box.y0 + 1, 24);
    EXPECT_EQ(gpu.validation_errors(), 0u) << gpu.last_validation_error();
}

TEST(UiContext, SizesScaleWithTheImageHeight) {
    AssetStore assets;
    UiContext ui(assets);
    ui.begin_frame({640, 360}, 0.016f);
    EXPECT_FLOAT_EQ(ui.scale(), 0.5f);
    const float half = ImGui::CalcTextSize("HEE").y;
    ScreenLayer layer;
    ui.end_frame(layer);
    ui.begin_frame({1280, 720}, 0.016f);
    EXPECT_NEAR(ImGui::CalcTextSize("HEE").y, 2 * half, 0.01);
    ui.end_frame(layer);
}

TEST(UiContext, AMissingFontFileFallsBackToTheBuiltInOneWithAWarning) {
    AssetStore assets;
    UiOptions options;
    options.font_file = "/nonexistent/font.ttf";
    UiContext ui(assets, options);
    EXPECT_NE(ui.font_warning().find("/nonexistent/font.ttf"), std::string::npos) << ui.font_warning();
    ui.begin_frame({1280, 720}, 0.016f);
    EXPECT_GE(ImGui::CalcTextSize("H").y, 20.0f);
    ScreenLayer layer;
    ImGui::GetForegroundDrawList()->AddText(ImVec2(0, 0), IM_COL32_WHITE, "H");
    ui.end_frame(layer);
    EXPECT_FALSE(layer.empty());
}

TEST(UiContext, EndingAFrameNeverBegunIsAnError) {
    AssetStore assets;
    UiContext ui(assets);
    ScreenLayer layer;
    EXPECT_THROW(ui.end_frame(layer), std::logic_error);
}

}  // namespace cave
