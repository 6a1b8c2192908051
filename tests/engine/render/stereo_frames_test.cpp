// A display's frames as files (StereoFrameWriter): what `cave run` and `cave render` both
// write for each stereo output. CPU tier: images made by hand, PNGs read back.
#include "cave/render/stereo_frames.hpp"

#include <gtest/gtest.h>

#include "test_paths.hpp"

namespace cave {

namespace {

ImageRgba8 solid(std::uint8_t r, std::uint8_t g, std::uint8_t b) {
    ImageRgba8 image;
    image.width = 4;
    image.height = 2;
    for (std::uint32_t i = 0; i < image.width * image.height; ++i) image.pixels.insert(image.pixels.end(), {r, g, b, 255});
    return image;
}

bool same(const ImageRgba8& a, const ImageRgba8& b) { return a.width == b.width && a.height == b.height && a.pixels == b.pixels; }

}  // namespace

TEST(StereoFrames, OneImageModesWriteTheFrameAsItIs) {
    const auto dir = test::output_dir("stereo-frames-single");
    StereoFrameWriter frames(StereoOutput::single);
    EXPECT_EQ(frames.eyes(), 1u);
    const auto written = frames.add(dir / "frame_00000.png", 0, solid(10, 20, 30));
    ASSERT_EQ(written.size(), 1u);
    EXPECT_EQ(written[0], dir / "frame_00000.png");
    EXPECT_TRUE(same(read_png(written[0]), solid(10, 20, 30)));
}

TEST(StereoFrames, PairsWriteLeftAndRightFiles) {
    const auto dir = test::output_dir("stereo-frames-pairs");
    StereoFrameWriter frames(StereoOutput::two_images);
    EXPECT_EQ(frames.eyes(), 2u);
    EXPECT_EQ(frames.files(dir / "shot.png"), (std::vector<std::filesystem::path>{dir / "shot-left.png", dir / "shot-right.png"}));
    EXPECT_EQ(frames.add(dir / "shot.png", 0, solid(255, 0, 0)), (std::vector<std::filesystem::path>{dir / "shot-left.png"}));
    EXPECT_EQ(frames.add(dir / "shot.png", 1, solid(0, 0, 255)), (std::vector<std::filesystem::path>{dir / "shot-right.png"}));
    EXPECT_TRUE(same(read_png(dir / "shot-left.png"), solid(255, 0, 0)));
    EXPECT_TRUE(same(read_png(dir / "shot-right.png"), solid(0, 0, 255)));
    EXPECT_FALSE(std::filesystem::exists(dir / "shot.png"));
}

TEST(StereoFrames, CompositionsWaitForTheRightEyeAndWriteOneFile) {
    const auto dir = test::output_dir("stereo-frames-composed");
    const ImageRgba8 left = solid(200, 40, 60), right = solid(30, 150, 250);
    for (StereoOutput output : {StereoOutput::anaglyph, StereoOutput::column_interleaved}) {
        StereoFrameWriter frames(output);
        const auto file = dir / (output == StereoOutput::anaglyph ? "anaglyph.png" : "interleaved.png");
        EXPECT_TRUE(frames.add(file, 0, left).empty()) << "the left eye waits for the right";
        EXPECT_FALSE(std::filesystem::exists(file));
        EXPECT_EQ(frames.add(file, 1, right), (std::vector<std::filesystem::path>{file}));
        const ImageRgba8 expected = output == StereoOutput::anaglyph ? compose_anaglyph(left, right) : compose_column_interleaved(left, right);
        EXPECT_TRUE(same(read_png(file), expected));
    }
}

}  // namespace cave
