#include "cave/scene/animation.hpp"

#include <gtest/gtest.h>

namespace cave {

namespace {
AnimationSampler translation_sampler(Interpolation interpolation) {
    AnimationSampler s;
    s.interpolation = interpolation;
    s.times = {0.0f, 1.0f, 3.0f};
    if (interpolation == Interpolation::cubic_spline) {
        // in-tangent, value, out-tangent per key
        s.values = {vec4(0), vec4(0, 0, 0, 0), vec4(1, 0, 0, 0), vec4(0), vec4(2, 0, 0, 0), vec4(0), vec4(0), vec4(4, 0, 0, 0), vec4(0)};
    } else {
        s.values = {vec4(0, 0, 0, 0), vec4(2, 0, 0, 0), vec4(4, 6, 0, 0)};
    }
    return s;
}
}  // namespace

TEST(AnimationSampling, StepHoldsTheLastKey) {
    const auto s = translation_sampler(Interpolation::step);
    EXPECT_EQ(sample(s, AnimationPath::translation, 0.5f), vec4(0));
    EXPECT_EQ(sample(s, AnimationPath::translation, 1.0f), vec4(2, 0, 0, 0));
    EXPECT_EQ(sample(s, AnimationPath::translation, 2.9f), vec4(2, 0, 0, 0));
    EXPECT_EQ(sample(s, AnimationPath::translation, 3.5f), vec4(4, 6, 0, 0));
}

TEST(AnimationSampling, LinearInterpolatesBetweenKeys) {
    const auto s = translation_sampler(Interpolation::linear);
    EXPECT_EQ(sample(s, AnimationPath::translation, 0.5f), vec4(1, 0, 0, 0));
    EXPECT_EQ(sample(s, AnimationPath::translation, 2.0f), vec4(3, 3, 0, 0));
}

TEST(AnimationSampling, CubicSplineFollowsHermiteWithScaledTangents) {
    const auto s = translation_sampler(Interpolation::cubic_spline);
    // Keys hit exactly.
    EXPECT_FLOAT_EQ(sample(s, AnimationPath::translation, 1.0f).x, 2.0f);
    // Segment 0 at u = 0.5: h00 p0 + h10 m0 + h01 p1 + h11 m1 with p0 = 0, m0 = 1 * 1,
    // p1 = 2, m1 = 0: 0.125 * 1 + 0.5 * 2 = 1.125.
    EXPECT_FLOAT_EQ(sample(s, AnimationPath::translation, 0.5f).x, 1.125f);
    // Segment 1 (delta 2) at u = 0.5, zero tangents: the plain midpoint 3.
    EXPECT_FLOAT_EQ(sample(s, AnimationPath::translation, 2.0f).x, 3.0f);
}

TEST(AnimationSampling, RotationsStayUnit) {
    AnimationSampler s;
    s.interpolation = Interpolation::cubic_spline;
    s.times = {0.0f, 1.0f};
    const vec4 a(0, 0, 0, 1), b(0, 0, 1, 0);
    s.values = {vec4(0), a, vec4(0.3f), vec4(0.3f), b, vec4(0)};
    for (float t = 0.0f; t <= 1.0f; t += 0.1f) EXPECT_NEAR(glm::length(sample(s, AnimationPath::rotation, t)), 1.0f, 1e-5f);
}

TEST(AnimationSampling, EmptySamplerGivesIdentityValues) {
    AnimationSampler s;
    EXPECT_EQ(sample(s, AnimationPath::scale, 1.0f), vec4(1));
    EXPECT_EQ(sample(s, AnimationPath::rotation, 1.0f), vec4(0, 0, 0, 1));
}

}  // namespace cave
