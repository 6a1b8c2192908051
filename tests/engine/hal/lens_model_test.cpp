// The lens model (pinhole + Brown-Conrady distortion) that depth frames carry and cave
// calibrate-intrinsics writes: undistort inverts the distortion, unproject inverts project,
// a pinhole lens is exactly the pinhole, the JSON round-trips, bad input is a clear error.
#include "cave/hal/lens_model.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace cave {

namespace {

// A Kinect IR camera's size at 320 x 240 with barrel distortion.
LensModel true_lens() {
    LensModel lens;
    lens.fx = 300.0f, lens.fy = 302.0f, lens.cx = 163.0f, lens.cy = 117.0f;
    lens.k1 = -0.22f, lens.k2 = 0.06f, lens.p1 = 0.0012f, lens.p2 = -0.0008f;
    return lens;
}

}  // namespace

TEST(LensModel, UndistortInvertsTheDistortionAcrossTheImage) {
    const LensModel lens = true_lens();
    double worst = 0.0;
    for (float x = -0.5f; x <= 0.5f; x += 0.05f)
        for (float y = -0.4f; y <= 0.4f; y += 0.05f) {
            const vec3 p{x, y, 1.0f};
            const vec2 seen = lens.project(p);
            const vec2 ideal = lens.undistort(seen);
            const vec2 pinhole{lens.fx * x + lens.cx, lens.fy * y + lens.cy};
            worst = std::max(worst, static_cast<double>(glm::length(ideal - pinhole)));
        }
    EXPECT_LT(worst, 0.01) << "pixels";
    LensModel pinhole = lens;
    pinhole.k1 = pinhole.k2 = pinhole.p1 = pinhole.p2 = 0.0f;
    EXPECT_EQ(pinhole.undistort({12.5f, 40.0f}), vec2(12.5f, 40.0f));
}

TEST(LensModel, JsonRoundTripsAndBadFieldsAreNamed) {
    const LensModel lens = true_lens();
    const Json j = lens_model_json(lens);
    const LensModel back = read_lens_model(ConfigNode(j, "lens.json"));
    EXPECT_EQ(back.fx, lens.fx);
    EXPECT_EQ(back.k2, lens.k2);
    EXPECT_EQ(back.p2, lens.p2);
    const auto error = [](const char* text) -> std::string {
        try {
            read_lens_model(ConfigNode(parse_json(text, "lens.json")));
        } catch (const ConfigError& e) {
            return e.what();
        }
        return "(read)";
    };
    EXPECT_NE(error(R"({"fx": 0, "fy": 1, "cx": 0, "cy": 0})").find("/fx"), std::string::npos);
    EXPECT_NE(error(R"({"fx": 1, "fy": 1, "cx": 0, "cy": 0, "distortion": [0, 0]})").find("[k1, k2, p1, p2, k3]"), std::string::npos);
    EXPECT_NE(error(R"({"fx": 1, "fy": 1, "cx": 0})").find("cy"), std::string::npos);
}

TEST(LensModel, UnprojectFindsThePointProjectSaw) {
    const LensModel lens = true_lens();
    double worst = 0.0;
    for (float x = -0.5f; x <= 0.5f; x += 0.05f)
        for (float y = -0.4f; y <= 0.4f; y += 0.05f) {
            const vec3 p = vec3{x, y, 1.0f} * 2.5f;
            const vec3 back = lens.unproject(lens.project(p), p.z);
            worst = std::max(worst, static_cast<double>(glm::distance(back, p)));
        }
    EXPECT_LT(worst, 1e-4) << "metres at 2.5 m";
    // The distortion matters there: a corner pixel's ray taken as the pinhole's is far off.
    const vec3 corner{0.5f, 0.4f, 1.0f};
    EXPECT_GT(glm::distance(lens.pinhole().unproject(lens.project(corner), 1.0f), corner), 0.05f);
    // Without distortion it is the plain pinhole, bit for bit.
    const LensModel pinhole = lens.pinhole();
    EXPECT_FALSE(pinhole.distorted());
    EXPECT_EQ(pinhole.unproject({40.0f, 200.0f}, 2.0f), vec3((40.0f - 163.0f) / 300.0f * 2.0f, (200.0f - 117.0f) / 302.0f * 2.0f, 2.0f));
    EXPECT_EQ(pinhole.project({0.3f, -0.2f, 2.0f}), vec2(300.0f * 0.3f / 2.0f + 163.0f, 302.0f * -0.2f / 2.0f + 117.0f));
}

}  // namespace cave
