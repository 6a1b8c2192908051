// The projectors' correction on the CPU (the reference the GPU pass is held to): the
// identity gives the image back bit for bit, an analytic warp puts the test pattern's
// crosshairs where it says to within half a pixel, blends scale in linear light; the JSON
// grid and PFM files, written here by hand, read as they say, and broken ones are errors
// naming the file and field.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>

#include "cave/core/config.hpp"
#include "cave/warp/correction.hpp"
#include "cave/warp/correction_files.hpp"
#include "test_paths.hpp"
#include "warp_test_support.hpp"

namespace cave {
namespace {

namespace fs = std::filesystem;

// The centroid of the pure green pixels within `radius` of `near` (a crosshair's arms).
vec2 crosshair_near(const ImageRgba8& img, vec2 near, float radius) {
    double sx = 0, sy = 0, n = 0;
    for (std::uint32_t y = 0; y < img.height; ++y)
        for (std::uint32_t x = 0; x < img.width; ++x) {
            const std::uint8_t* p = img.at(x, y);
            if (std::abs(static_cast<float>(x) + 0.5f - near.x) > radius || std::abs(static_cast<float>(y) + 0.5f - near.y) > radius) continue;
            // Green, weighted by how green: the warped arms are blended over black.
            const double g = p[1] > p[0] + 40 && p[1] > p[2] + 40 ? p[1] - std::max(p[0], p[2]) : 0;
            sx += g * (x + 0.5), sy += g * (y + 0.5), n += g;
        }
    return n > 0 ? vec2(static_cast<float>(sx / n), static_cast<float>(sy / n)) : vec2(-1.0f);
}

// A smooth analytic warp: output (s, t) shows the image at (u, v) = s + a (s - 0.5)^2 ... (a
// keystone and a bow, what a projector off axis onto a curved wall needs), sampled on a grid.
vec2 analytic(vec2 st) {
    const float u = st.x + 0.06f * (st.y - 0.5f) + 0.05f * (st.x - 0.5f) * (st.x - 0.5f);
    const float v = st.y + 0.04f * std::sin(3.14159265f * st.x) - 0.02f;
    return {u, v};
}

WarpMap sampled(std::uint32_t columns, std::uint32_t rows) {
    WarpMap w;
    w.columns = columns;
    w.rows = rows;
    for (std::uint32_t y = 0; y < rows; ++y)
        for (std::uint32_t x = 0; x < columns; ++x)
            w.points.push_back(
                analytic({static_cast<float>(x) / static_cast<float>(columns - 1), static_cast<float>(y) / static_cast<float>(rows - 1)}));
    return w;
}

// Where the output must show the image point q: the (s, t) with analytic(s, t) = q (Newton).
vec2 inverse(vec2 q) {
    vec2 st = q;
    for (int i = 0; i < 40; ++i) {
        const vec2 f = analytic(st) - q;
        const float h = 1e-3f;
        const vec2 ds = (analytic(st + vec2(h, 0)) - analytic(st - vec2(h, 0))) / (2 * h);
        const vec2 dt = (analytic(st + vec2(0, h)) - analytic(st - vec2(0, h))) / (2 * h);
        const float det = ds.x * dt.y - ds.y * dt.x;
        st -= vec2(dt.y * f.x - dt.x * f.y, -ds.y * f.x + ds.x * f.y) / det;
    }
    return st;
}

fs::path dir_for(const std::string& name) {
    const fs::path d = test::output_dir("warp_" + name);
    fs::create_directories(d);
    return d;
}

}  // namespace

TEST(Warp, TheIdentityGivesTheImageBackBitForBit) {
    const ImageRgba8 pattern = make_test_pattern(320, 200, 32);
    ScreenCorrection none;
    ScreenCorrection identity;
    identity.warp = identity_warp(17, 9);
    const ImageRgba8 a = correct_image(none, pattern, 320, 200), b = correct_image(identity, pattern, 320, 200);
    EXPECT_EQ(a.pixels, pattern.pixels);
    EXPECT_EQ(b.pixels, pattern.pixels);
}

TEST(Warp, AnAnalyticWarpMovesTheCrosshairsWhereItSays) {
    const std::uint32_t w = 512, h = 384;
    const ImageRgba8 pattern = make_test_pattern(w, h);
    ScreenCorrection c;
    c.warp = sampled(65, 49);
    const ImageRgba8 out = correct_image(c, pattern, w, h);
    for (const vec2& cross : test_pattern_crosshairs(w, h)) {
        const vec2 st = inverse({cross.x / w, cross.y / h});
        const vec2 expected(st.x * w, st.y * h);
        const vec2 found = crosshair_near(out, expected, 8.0f);
        EXPECT_LT(glm::length(found - expected), 0.5f) << "crosshair at " << cross.x << "," << cross.y << ": expected " << expected.x << ","
                                                       << expected.y << ", found " << found.x << "," << found.y;
    }
}

TEST(Warp, BlendWeightsScaleLinearLightAndNothingIsBlack) {
    ImageRgba8 white;
    white.width = 8;
    white.height = 2;
    white.pixels.assign(8 * 2 * 4, 255);
    ScreenCorrection c;
    c.blend = BlendMask{2, 2, {1.0f, 0.0f, 1.0f, 0.0f}};  // a ramp from 1 (left) to 0 (right)
    const ImageRgba8 out = correct_image(c, white, 8, 2);
    for (std::uint32_t x = 0; x < 8; ++x) {
        const float weight = 1.0f - (static_cast<float>(x) + 0.5f) / 8.0f;
        const float c8 = static_cast<float>(out.at(x, 0)[0]) / 255.0f;
        const float linear = c8 <= 0.04045f ? c8 / 12.92f : std::pow((c8 + 0.055f) / 1.055f, 2.4f);
        EXPECT_NEAR(linear, weight, 0.01f) << x;
    }
    ScreenCorrection nothing;
    nothing.warp = WarpMap{2, 2, std::vector<vec2>(4, vec2(std::numeric_limits<float>::quiet_NaN()))};
    const ImageRgba8 black = correct_image(nothing, white, 8, 2);
    EXPECT_EQ(black.at(3, 1)[0], 0);
    EXPECT_EQ(black.at(3, 1)[3], 255);
}

TEST(Warp, TheJsonGridReadsAsWritten) {
    const fs::path d = dir_for("json");
    std::ofstream(d / "grid.json") << R"({"description": "by hand",
        "warp": {"columns": 2, "rows": 2, "points": [[0, 0], [1, 0], [0.1, 1], null]},
        "blend": {"columns": 3, "rows": 2, "weights": [1, 0.5, 0, 1, 0.5, 0]}})";
    const ScreenCorrection c = load_correction_json(d / "grid.json");
    ASSERT_TRUE(c.warp);
    EXPECT_EQ(c.warp->points[2], vec2(0.1f, 1.0f));
    EXPECT_TRUE(std::isnan(c.warp->points[3].x));
    ASSERT_TRUE(c.blend);
    EXPECT_FLOAT_EQ(c.blend->at(0.5f, 0.0f), 0.5f);
    write_correction_json(d / "again.json", c);
    const ScreenCorrection again = load_correction_json(d / "again.json");
    EXPECT_EQ(again.blend->weights, c.blend->weights);
    EXPECT_EQ(again.warp->points[1], c.warp->points[1]);
    const auto error = [&](const std::string& json) {
        std::ofstream(d / "bad.json") << json;
        return test::config_error_of([&] { (void)load_correction_json(d / "bad.json"); });
    };
    EXPECT_NE(error(R"({"warp": {"columns": 2, "rows": 2, "points": [[0, 0]]}})").find("bad.json: /warp/points: expected 2 x 2 points, got 1"),
              std::string::npos);
    EXPECT_NE(error(R"({"warp": {"columns": 1, "rows": 2, "points": []}})").find("/warp/columns"), std::string::npos);
    EXPECT_NE(error(R"({"blend": {"columns": 2, "rows": 2, "weights": [0, 0, 0, 2]}})").find("/blend/weights/3"), std::string::npos);
    EXPECT_NE(error(R"({"warp": {"columns": 2, "rows": 2, "points": [[0, 0], [1, 0], [0, 1], [1]]}})").find("/warp/points/3"), std::string::npos);
    EXPECT_NE(error(R"({"wrap": {}})").find("wrap"), std::string::npos);
}

TEST(Warp, PfmFilesWrittenByHandReadTopRowFirst) {
    const fs::path d = dir_for("pfm");
    // 2 x 2, three channels, little-endian (scale -1), rows bottom to top in the file.
    {
        std::ofstream f(d / "hand.pfm", std::ios::binary);
        f << "PF\n2 2\n-1.0\n";
        const float bottom[6] = {0.0f, 1.0f, 0.0f, 1.0f, 1.0f, 0.0f}, top[6] = {0.0f, 0.0f, 0.0f, 1.0f, 0.0f, 0.0f};
        f.write(reinterpret_cast<const char*>(bottom), sizeof bottom);
        f.write(reinterpret_cast<const char*>(top), sizeof top);
    }
    const FloatImage img = read_pfm(d / "hand.pfm");
    EXPECT_EQ(img.width, 2u);
    EXPECT_EQ(img.channels, 3u);
    EXPECT_FLOAT_EQ(img.values[1], 0.0f) << "the top row first: (0, 0)";
    EXPECT_FLOAT_EQ(img.values[6 + 1], 1.0f) << "then the bottom row: (0, 1)";
    write_pfm(d / "again.pfm", img);
    EXPECT_EQ(read_pfm(d / "again.pfm").values, img.values);
    const auto error = [&](const std::string& bytes) {
        std::ofstream(d / "bad.pfm", std::ios::binary) << bytes;
        return test::config_error_of([&] { (void)read_pfm(d / "bad.pfm"); });
    };
    EXPECT_NE(error("P6\n2 2\n255\n").find("bad.pfm: header: not a PFM file"), std::string::npos);
    EXPECT_NE(error("PF\n2 2\n-1.0\n" + std::string(20, '\0')).find("bad.pfm: data: 2 x 2 x 3 floats need 48 bytes, the file has 20"),
              std::string::npos)
        << error("PF\n2 2\n-1.0\n" + std::string(20, '\0'));
    EXPECT_NE(error("PF\n0 2\n-1.0\n").find("bad.pfm: size"), std::string::npos);
    EXPECT_NE(error("PF\n2 2\n0\n").find("bad.pfm: scale"), std::string::npos);
    EXPECT_NE(test::config_error_of([&] { (void)read_pfm(d / "missing.pfm"); }).find("missing.pfm"), std::string::npos);
}

}  // namespace cave
