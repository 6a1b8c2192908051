// The flame flip-book cave make-textures writes: what a sprite needs of it (no square
// showing, a flame's shape, the same flame from frame to frame, moving, looping) and the
// command itself.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "cave/core/config.hpp"
#include "cave/render/image.hpp"
#include "cave/visuals/flame_flipbook.hpp"
#include "cave_cli.hpp"

namespace cave {
namespace {

double mean_alpha(const ImageRgba8& f, std::uint32_t x0, std::uint32_t y0, std::uint32_t x1, std::uint32_t y1) {
    double sum = 0;
    for (std::uint32_t y = y0; y < y1; ++y)
        for (std::uint32_t x = x0; x < x1; ++x) sum += f.at(x, y)[3];
    return sum / (255.0 * (x1 - x0) * (y1 - y0));
}

double difference(const ImageRgba8& a, const ImageRgba8& b) {
    double sum = 0;
    for (std::size_t i = 0; i < a.pixels.size(); ++i) sum += std::abs(int(a.pixels[i]) - int(b.pixels[i]));
    return sum / (255.0 * static_cast<double>(a.pixels.size()));
}

TEST(FlameFlipbook, EveryFrameIsAFlameWithNoEdgeShowing) {
    const FlameFlipbookSpec spec;
    const ImageRgba8 atlas = make_flame_flipbook(spec);
    ASSERT_EQ(atlas.width, spec.columns * spec.frame_size);
    ASSERT_EQ(atlas.height, spec.rows * spec.frame_size);
    const std::uint32_t s = spec.frame_size;
    std::vector<double> cover;
    for (std::uint32_t k = 0; k < spec.frames(); ++k) {
        const ImageRgba8 f = flipbook_frame(atlas, spec, k);
        for (std::uint32_t i = 0; i < s; ++i)  // the frame's border is transparent
            for (const auto& [x, y] : {std::pair{i, 0u}, std::pair{i, s - 1}, std::pair{0u, i}, std::pair{s - 1, i}})
                ASSERT_EQ(f.at(x, y)[3], 0) << "frame " << k << " at " << x << "," << y;
        EXPECT_GT(mean_alpha(f, s * 3 / 8, s * 5 / 8, s * 5 / 8, s * 7 / 8), 0.7) << "the base burns, frame " << k;
        EXPECT_LT(mean_alpha(f, 0, 0, s / 4, s / 4) + mean_alpha(f, s * 3 / 4, 0, s, s / 4), 0.02) << "the top corners are air, frame " << k;
        for (std::size_t p = 0; p < f.pixels.size(); p += 4)  // premultiplied: no colour brighter than its alpha
            ASSERT_LE(std::max({f.pixels[p], f.pixels[p + 1], f.pixels[p + 2]}), f.pixels[p + 3]);
        cover.push_back(mean_alpha(f, 0, 0, s, s));
    }
    const double mean = std::accumulate(cover.begin(), cover.end(), 0.0) / static_cast<double>(cover.size());
    for (double c : cover) EXPECT_NEAR(c, mean, 0.3 * mean) << "no frame pops out";
}

TEST(FlameFlipbook, ItMovesFromFrameToFrameAndItsLastFrameRunsOnIntoItsFirst) {
    const FlameFlipbookSpec spec;
    const ImageRgba8 atlas = make_flame_flipbook(spec);
    std::vector<double> steps;
    for (std::uint32_t k = 0; k + 1 < spec.frames(); ++k)
        steps.push_back(difference(flipbook_frame(atlas, spec, k), flipbook_frame(atlas, spec, k + 1)));
    std::sort(steps.begin(), steps.end());
    const double median = steps[steps.size() / 2];
    EXPECT_GT(steps.front(), 0.0) << "every frame differs from the next";
    const double wrap = difference(flipbook_frame(atlas, spec, spec.frames() - 1), flipbook_frame(atlas, spec, 0));
    EXPECT_LT(wrap, 2.0 * median) << "the loop's seam is no bigger a step than the others";
    EXPECT_GT(difference(flipbook_frame(atlas, spec, 0), flipbook_frame(atlas, spec, spec.frames() / 2)), 2.0 * median)
        << "half a loop away it is another flame";
}

TEST(FlameFlipbook, TheSeedMakesItAndNothingElse) {
    FlameFlipbookSpec a, b;
    b.seed = 2;
    EXPECT_EQ(make_flame_flipbook(a).pixels, make_flame_flipbook(a).pixels);
    EXPECT_NE(make_flame_flipbook(a).pixels, make_flame_flipbook(b).pixels);
    FlameFlipbookSpec bad;
    bad.frame_size = 4;
    EXPECT_THROW(make_flame_flipbook(bad), std::invalid_argument);
}

TEST(FlameFlipbook, TheGameTakesTheBuiltTextureWhichIsTheSameAsOneMadeNow) {
    // The build wrote build/content/textures/flames.png beside this program's bin/.
    AssetStore assets;
    const Texture& t = assets.get(add_flame_flipbook(assets));
    const ImageRgba8 made = make_flame_flipbook({});
    EXPECT_EQ(t.width, static_cast<int>(made.width));
    EXPECT_EQ(t.rgba, made.pixels);
}

TEST(FlameFlipbook, MakeTexturesWritesTheAtlasAndItsLayout) {
    const auto out = std::filesystem::path(CAVE_TEST_OUTPUT_DIR) / "make-textures";
    std::filesystem::remove_all(out);
    const auto r = test::run_cave("make-textures --out " + out.string() + " --frames 4,2 --frame-size 32 --json");
    ASSERT_EQ(r.status, 0) << r.output;
    const ImageRgba8 atlas = read_png(out / "flames.png");
    EXPECT_EQ(atlas.width, 128u);
    EXPECT_EQ(atlas.height, 64u);
    const Json layout = load_json_file(out / "flames.json").root;
    EXPECT_EQ(layout["columns"], 4);
    EXPECT_EQ(layout["rows"], 2);
    EXPECT_EQ(layout["frames"], 8);
    EXPECT_EQ(layout["frame_size"], 32);
    EXPECT_EQ(test::run_cave("make-textures").status, 2);
    EXPECT_EQ(test::run_cave("make-textures --out " + out.string() + " --frames 3").status, 2);
    EXPECT_EQ(test::run_cave("make-textures --out " + out.string() + " --frame-size 4").status, 2);
}

}  // namespace
}  // namespace cave
