// MPCDI 2.0 exports written out here by hand, laid out as the tools that write them do
// (docs/display.md): an identity warp gives the image back bit for bit; two projectors'
// alpha maps (gamma 2.2) sum to one over their overlap; a display's screens take their
// regions; broken exports are errors naming the file and field; our writer reads back.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "cave/core/config.hpp"
#include "cave/render/image.hpp"
#include "cave/warp/correction_files.hpp"
#include "test_paths.hpp"
#include "warp_test_support.hpp"

namespace cave {
namespace {

namespace fs = std::filesystem;

// A PFM as the MPCDI tools write it: little-endian, the first row in the file the bottom one.
void write_pfm_by_hand(const fs::path& file, std::uint32_t w, std::uint32_t h, const std::function<vec2(std::uint32_t, std::uint32_t)>& uv_up) {
    std::ofstream f(file, std::ios::binary);
    f << "PF\n" << w << " " << h << "\n-1.000000\n";
    for (std::uint32_t row = 0; row < h; ++row) {  // the bottom row first
        const std::uint32_t y = h - 1 - row;  // its place from the top
        for (std::uint32_t x = 0; x < w; ++x) {
            const vec2 uv = uv_up(x, y);
            const float px[3] = {uv.x, uv.y, 0.0f};
            f.write(reinterpret_cast<const char*>(px), sizeof px);
        }
    }
}

// Identity, as texels at their centres: (u, v) with v up from the bottom.
vec2 identity_up(std::uint32_t x, std::uint32_t y, std::uint32_t w, std::uint32_t h) {
    return {(static_cast<float>(x) + 0.5f) / static_cast<float>(w), 1.0f - (static_cast<float>(y) + 0.5f) / static_cast<float>(h)};
}

// A grey PNG of linear weights, gamma-encoded (value = weight ^ (1 / 2.2)).
void write_alpha(const fs::path& file, std::uint32_t w, std::uint32_t h, const std::function<float(std::uint32_t)>& weight_at_column) {
    ImageRgba8 img;
    img.width = w;
    img.height = h;
    img.pixels.resize(std::size_t{w} * h * 4, 255);
    for (std::uint32_t y = 0; y < h; ++y)
        for (std::uint32_t x = 0; x < w; ++x) {
            const auto v = static_cast<std::uint8_t>(std::lround(255.0 * std::pow(weight_at_column(x), 1.0 / 2.2)));
            std::uint8_t* p = &img.pixels[(std::size_t{y} * w + x) * 4];
            p[0] = p[1] = p[2] = v;
        }
    write_png(file, img);
}

// Two 64 x 48 projectors side by side on a 112-pixel-wide buffer: 16 columns overlap.
constexpr std::uint32_t W = 64, H = 48, overlap = 16;

fs::path two_projectors(const std::string& name, const std::string& left_region_attrs = "") {
    const fs::path d = test::output_dir("mpcdi_" + name);
    fs::remove_all(d);
    fs::create_directories(d);
    // Attribute names as different tools write them: Xresolution and xResolution.
    std::ofstream(d / "mpcdi.xml") << R"(<?xml version="1.0" encoding="UTF-8"?>
<MPCDI profile="2d" geometry="1" color="1" date="2026-12-25 10:00:00" version="2.0">
  <display>
    <buffer id="buffer0" Xresolution="112" Yresolution="48">
      <region id="left" Xresolution="64" Yresolution="48" x="0" y="0" xsize="0.571" ysize="1" )"
                                   << left_region_attrs << R"(/>
      <region id="right" xResolution="64" yResolution="48" x="0.429" y="0" xSize="0.571" ySize="1"/>
    </buffer>
  </display>
  <files>
    <fileset region="left">
      <geometryWarpFile><path>left.pfm</path><geometricUnit>unknown</geometricUnit><interpolation>linear</interpolation></geometryWarpFile>
      <alphaMap><path>left_alpha.png</path><componentDepth>1</componentDepth><bitDepth>8</bitDepth><gammaEmbedded>2.2</gammaEmbedded></alphaMap>
    </fileset>
    <fileset region="right">
      <geometryWarpFile><path>right.pfm</path><interpolation>linear</interpolation></geometryWarpFile>
      <alphaMap><path>right_alpha.png</path><componentDepth>1</componentDepth><bitDepth>8</bitDepth><gammaEmbedded>2.2</gammaEmbedded></alphaMap>
    </fileset>
  </files>
</MPCDI>
)";
    for (const char* region : {"left", "right"})
        write_pfm_by_hand(d / (std::string(region) + ".pfm"), W, H, [](std::uint32_t x, std::uint32_t y) { return identity_up(x, y, W, H); });
    // Linear ramps across the overlap: the left fades out over its last 16 columns, the right in over its first.
    const auto ramp = [](std::uint32_t i) { return (static_cast<float>(i) + 0.5f) / static_cast<float>(overlap); };
    write_alpha(d / "left_alpha.png", W, H, [&](std::uint32_t x) { return x < W - overlap ? 1.0f : 1.0f - ramp(x - (W - overlap)); });
    write_alpha(d / "right_alpha.png", W, H, [&](std::uint32_t x) { return x >= overlap ? 1.0f : ramp(x); });
    return d;
}

}  // namespace

TEST(Mpcdi, AnIdentityWarpGivesTheImageBackBitForBit) {
    const fs::path d = two_projectors("identity");
    const auto regions = load_mpcdi(d);
    ASSERT_EQ(regions.size(), 2u);
    const MpcdiRegion& right = regions.at("right");
    EXPECT_EQ(right.width, W) << "xResolution read as Xresolution";
    ASSERT_TRUE(right.correction.warp);
    EXPECT_TRUE(right.correction.warp->texel_centres);
    ScreenCorrection warp_only = right.correction;
    warp_only.blend.reset();
    const ImageRgba8 pattern = make_test_pattern(W, H, 8);
    EXPECT_EQ(correct_image(warp_only, pattern, W, H).pixels, pattern.pixels);
    // The top row of the region shows the top of the content: v is up in the file.
    EXPECT_NEAR(right.correction.warp->at(0.5f, 0.0f).y, 0.5f / H, 1e-6f);
}

TEST(Mpcdi, TwoProjectorsBlendsSumToOneOverTheirOverlap) {
    const auto regions = load_mpcdi(two_projectors("overlap"));
    const BlendMask& left = *regions.at("left").correction.blend;
    const BlendMask& right = *regions.at("right").correction.blend;
    // Buffer column b (0..111): the left projector's column b, the right's b - 48.
    float worst = 0.0f;
    for (std::uint32_t b = 0; b < 112; ++b) {
        const auto weight = [&](const BlendMask& m, int column) {
            if (column < 0 || column >= static_cast<int>(W)) return 0.0f;
            return m.at((static_cast<float>(column) + 0.5f) / W, 0.5f);
        };
        const float sum = weight(left, static_cast<int>(b)) + weight(right, static_cast<int>(b) - static_cast<int>(W - overlap));
        worst = std::max(worst, std::abs(sum - 1.0f));
    }
    EXPECT_LT(worst, 0.01f) << "8-bit maps at gamma 2.2: within a percent of one";
    EXPECT_NEAR(left.at(0.1f, 0.5f), 1.0f, 1e-6f);
}

TEST(Mpcdi, ADisplaysScreensTakeTheirRegions) {
    const fs::path d = two_projectors("display");
    std::ofstream(d / "display.json") << R"({"name": "pair", "output": {"width": 128, "height": 48}, "screens": [
        {"name": "left", "lower_left": [-1, 0, -1], "lower_right": [0, 0, -1], "upper_left": [-1, 1, -1], "viewport": [0, 0, 64, 48],
         "correction": {"mpcdi": "."}},
        {"name": "west", "lower_left": [0, 0, -1], "lower_right": [1, 0, -1], "upper_left": [0, 1, -1], "viewport": [64, 0, 64, 48],
         "correction": {"mpcdi": "mpcdi.xml", "region": "right"}}]})";
    const DisplayConfig display = load_display_config(d / "display.json");
    ASSERT_TRUE(display.screens[0].correction);
    EXPECT_EQ(display.screens[0].correction->mpcdi_region, "left") << "the screen's name by default";
    const auto corrections = load_screen_corrections(display);
    ASSERT_EQ(corrections.size(), 2u);
    EXPECT_TRUE(corrections.at("west").blend);
    std::ofstream(d / "wrong.json") << R"({"name": "wrong", "output": {"width": 64, "height": 48}, "screens": [
        {"name": "north", "lower_left": [-1, 0, -1], "lower_right": [0, 0, -1], "upper_left": [-1, 1, -1], "viewport": [0, 0, 64, 48],
         "correction": {"mpcdi": "."}}]})";
    const std::string e = test::config_error_of([&] { (void)load_screen_corrections(load_display_config(d / "wrong.json")); });
    EXPECT_NE(e.find("/screens/0/correction/region"), std::string::npos) << e;
    EXPECT_NE(e.find("has no region \"north\" (it has: left, right)"), std::string::npos) << e;
}

TEST(Mpcdi, BrokenExportsAreErrorsNamingTheFileAndField) {
    const fs::path d = two_projectors("broken");
    // A warp finer than the projector's pixels: a PFM of the wrong size.
    write_pfm_by_hand(d / "left.pfm", 128, 48, [](std::uint32_t x, std::uint32_t y) { return identity_up(x, y, 128, 48); });
    std::string e = test::config_error_of([&] { (void)load_mpcdi(d); });
    EXPECT_NE(e.find("left.pfm: /MPCDI/files/fileset[@region='left']/geometryWarpFile: a warp of 128x48 for region \"left\" of 64x48 pixels"),
              std::string::npos)
        << e;
    write_pfm_by_hand(d / "left.pfm", W, H, [](std::uint32_t x, std::uint32_t y) { return identity_up(x, y, W, H); });
    // A mask of the wrong size.
    write_alpha(d / "right_alpha.png", 1, 48, [](std::uint32_t) { return 1.0f; });
    e = test::config_error_of([&] { (void)load_mpcdi(d); });
    EXPECT_NE(e.find("right_alpha.png: /MPCDI/files/fileset[@region='right']/alphaMap: a map of 1x48"), std::string::npos) << e;
    write_alpha(d / "right_alpha.png", W, H, [](std::uint32_t) { return 1.0f; });
    EXPECT_EQ(test::config_error_of([&] { (void)load_mpcdi(d); }), "(loaded)");
    // A file the XML names that is not there; a truncated PFM.
    fs::remove(d / "right.pfm");
    e = test::config_error_of([&] { (void)load_mpcdi(d); });
    EXPECT_NE(e.find("fileset[@region='right']/geometryWarpFile/path: \"right.pfm\": no such file"), std::string::npos) << e;
    std::ofstream(d / "right.pfm", std::ios::binary) << "PF\n64 48\n-1.0\n" << std::string(100, '\0');
    EXPECT_NE(test::config_error_of([&] { (void)load_mpcdi(d); }).find("right.pfm: data:"), std::string::npos);
    // The XML itself.
    const auto xml_error = [&](const std::string& xml) {
        const fs::path bad = d / "bad";
        fs::create_directories(bad);
        std::ofstream(bad / "mpcdi.xml") << xml;
        return test::config_error_of([&] { (void)load_mpcdi(bad); });
    };
    EXPECT_NE(xml_error("<MPCDI profile=\"3d\" version=\"2.0\"/>").find("/MPCDI/@profile: \"3d\": only the 2d profile"), std::string::npos);
    EXPECT_NE(xml_error("<nope/>").find("the root element is not <MPCDI>"), std::string::npos);
    EXPECT_NE(
        xml_error("<MPCDI profile=\"2d\"><display><buffer id=\"b\"><region id=\"a\" Xresolution=\"x\" Yresolution=\"4\"/></buffer></display></MPCDI>")
            .find("region[@id='a']/@Xresolution: \"x\" is not a number"),
        std::string::npos);
    EXPECT_NE(xml_error("<MPCDI profile=\"2d\"><display><buffer id=\"b\"><region id=\"a\" Xresolution=\"4\" Yresolution=\"4\"/></buffer></display>"
                        "<files><fileset region=\"z\"/></files></MPCDI>")
                  .find("a fileset for region \"z\", which <display> does not have"),
              std::string::npos);
    EXPECT_NE(xml_error("<MPCDI profile=\"2d\"").find("not XML"), std::string::npos);
    EXPECT_NE(xml_error(std::string("PK\x03\x04", 4) + "zip").find("unzip it"), std::string::npos);
}

TEST(Mpcdi, WhatWeWriteReadsBack) {
    const fs::path d = test::output_dir("mpcdi_written");
    MpcdiRegion r;
    r.id = "front";
    r.width = 40;
    r.height = 30;
    WarpMap w = identity_warp(5, 4);
    for (vec2& p : w.points) p = vec2(0.05f) + p * 0.9f;  // the image shrunk into the middle
    r.correction.warp = w;
    r.correction.blend = BlendMask{2, 2, {1.0f, 0.25f, 1.0f, 0.25f}};
    write_mpcdi(d, {r});
    const auto back = load_mpcdi(d);
    const ScreenCorrection& c = back.at("front").correction;
    for (const float s : {0.1f, 0.5f, 0.9f})
        for (const float t : {0.2f, 0.7f}) {
            EXPECT_NEAR(c.warp->at(s, t).x, w.at(s, t).x, 1e-5f);
            EXPECT_NEAR(c.warp->at(s, t).y, w.at(s, t).y, 1e-5f);
            EXPECT_NEAR(c.blend->at(s, t), r.correction.blend->at(s, t), 0.01f);
        }
}

}  // namespace cave
