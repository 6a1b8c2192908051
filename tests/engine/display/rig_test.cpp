#include "cave/display/rig.hpp"

#include <gtest/gtest.h>

#include "cave/core/rng.hpp"
#include "cave/display/off_axis.hpp"
#include "test_paths.hpp"

namespace cave {

namespace {
DisplayConfig kassel() { return load_display_config(test::content("displays/kassel-cave.json")); }

std::string error_of(const std::string& json) {
    try {
        parse_display_config(parse_json(json, "d.json"));
    } catch (const ConfigError& e) {
        return e.what();
    }
    return "(loaded)";
}

const Screen& screen(const DisplayConfig& d, const std::string& name) {
    for (const Screen& s : d.screens)
        if (s.name == name) return s;
    throw std::out_of_range(name);
}

vec3 random_eye(Pcg32& rng) {
    return {static_cast<float>(rng.uniform(-1.15, 1.15)), static_cast<float>(rng.uniform(0.3, 2.2)), static_cast<float>(rng.uniform(-1.15, 1.15))};
}
}  // namespace

TEST(DisplayConfig, KasselCaveIsThePapersLayout) {
    const DisplayConfig d = kassel();
    EXPECT_EQ(d.width, 3072u);
    EXPECT_EQ(d.height, 768u);
    EXPECT_DOUBLE_EQ(d.refresh_hz, 120.0);
    ASSERT_EQ(d.screens.size(), 3u);
    // Six stripes of (100 - 3 * 25) / 6 percent: 128 pixels; views 25% = 768 pixels wide.
    const double stripe = (100.0 - 3 * 25.0) / 6.0 / 100.0 * 3072.0;
    EXPECT_DOUBLE_EQ(stripe, 128.0);
    EXPECT_EQ(screen(d, "left").viewport.x, 128);
    EXPECT_EQ(screen(d, "centre").viewport.x, static_cast<std::int32_t>((0.25 + 3 * stripe / 3072.0) * 3072.0));
    EXPECT_EQ(screen(d, "right").viewport.x, static_cast<std::int32_t>(std::lround((0.5 + 5 * stripe / 3072.0) * 3072.0)));
    for (const Screen& s : d.screens) {
        EXPECT_EQ(s.viewport.width, 768u);
        EXPECT_NEAR(glm::length(s.lower_right - s.lower_left), 2.5f, 1e-6f);
        EXPECT_NEAR(glm::length(s.upper_left - s.lower_left), 2.5f, 1e-6f);
    }
}

TEST(DisplayConfig, ErrorsNameTheField) {
    const std::string screens =
        R"("screens": [{"name": "a", "lower_left": [0,0,-1], "lower_right": [1,0,-1], "upper_left": [0,1,-1], "viewport": [0,0,100,100]}])";
    EXPECT_EQ(error_of(R"({"output": {"width": 100, "height": 100}, )" + screens + "}"), "(loaded)");
    EXPECT_EQ(error_of(R"({"output": {"width": 50, "height": 100}, )" + screens + "}"),
              "d.json: /screens/0/viewport: viewport [0, 0, 100, 100] leaves the 50x100 output");
    // Found by the config_files fuzz target: a number past an int's range was cast first.
    const std::string far =
        R"("screens": [{"name": "a", "lower_left": [0,0,-1], "lower_right": [1,0,-1], "upper_left": [0,1,-1], "viewport": [1e308,0,10,10]}])";
    EXPECT_EQ(error_of(R"({"output": {"width": 100, "height": 100}, )" + far + "}").find("d.json: /screens/0/viewport: viewport [1"), 0u);
    EXPECT_EQ(error_of(R"({"output": {"width": 100, "height": 100}, "stereo": {"mode": "anaglyph"}, )" + screens + "}"), "(loaded)");
    EXPECT_EQ(error_of(R"({"output": {"width": 100, "height": 100}, "stereo": {"mode": "quad_buffer"}, )" + screens + "}"), "(loaded)");
    EXPECT_EQ(error_of(R"({"output": {"width": 100, "height": 100}, "stereo": {"mode": "quad"}, )" + screens + "}"),
              "d.json: /stereo/mode: expected \"mono\", \"pairs\", \"side_by_side\", \"top_bottom\", \"anaglyph\", "
              "\"column_interleaved\", \"mirror\" or \"quad_buffer\", got \"quad\"");
    EXPECT_EQ(
        error_of(
            R"({"output": {"width": 100, "height": 100}, "screens": [{"name": "a", "lower_left": [0,0,-1], "lower_right": [1,0,-1], "upper_left": [0.5,1,-1], "viewport": [0,0,100,100]}]})"),
        "d.json: /screens/0/upper_left: the screen's edges are not at right angles (lower_left->lower_right and lower_left->upper_left)");
    EXPECT_EQ(error_of(R"({"output": {"width": 100, "height": 100}, "screens": []})"), "d.json: /screens: a display needs at least one screen");
    EXPECT_EQ(error_of(R"({"output": {"width": 100}, )" + screens + "}"), "d.json: /output: missing required field \"height\"");
}

TEST(OffAxis, CentredEyeGivesASymmetricFrustumAndCornersMapToTheViewport) {
    const vec3 pa(-1, 0, -2), pb(1, 0, -2), pc(-1, 2, -2), eye(0, 1, 0);
    const OffAxisView o = off_axis_projection(pa, pb, pc, eye, 0.1f, 10.0f);
    EXPECT_NEAR(o.distance, 2.0f, 1e-6f);
    const mat4 sym = glm::perspectiveRH_ZO(2.0f * std::atan(0.5f), 1.0f, 0.1f, 10.0f);
    for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j) EXPECT_NEAR(o.projection[i][j], sym[i][j], 1e-5f);
    const vec4 corner = o.projection * o.view * vec4(pb + (pc - pa), 1.0f);  // upper right
    EXPECT_NEAR(corner.x / corner.w, 1.0f, 1e-5f);
    EXPECT_NEAR(corner.y / corner.w, 1.0f, 1e-5f);
}

// (c) With the head at the cube's centre, tracked mode equals the paper's cameras.
TEST(CaveRig, PaperModeEqualsTrackedModeAtTheCentre) {
    const DisplayConfig d = kassel();
    const HeadPose head{d.default_head, quat(1, 0, 0, 0)};
    const auto paper = rig_views(d, head, RigMode::paper);
    const auto tracked = rig_views(d, head, RigMode::tracked);
    ASSERT_EQ(paper.size(), 3u);
    for (std::size_t v = 0; v < paper.size(); ++v) {
        for (int i = 0; i < 4; ++i)
            for (int j = 0; j < 4; ++j) {
                EXPECT_NEAR(paper[v].view[i][j], tracked[v].view[i][j], 1e-5f) << paper[v].name;
                EXPECT_NEAR(paper[v].projection[i][j], tracked[v].projection[i][j], 1e-5f) << paper[v].name;
            }
    }
}

// (a) A point on the edge two walls share lands on the same physical point of both walls.
TEST(CaveRig, SharedEdgesMeetForRandomEyes) {
    const DisplayConfig d = kassel();
    Pcg32 rng = Pcg32::from_seed(4);
    for (int i = 0; i < 1000; ++i) {
        const HeadPose head{random_eye(rng), quat(1, 0, 0, 0)};
        const auto views = rig_views(d, head, RigMode::tracked);
        const float h = static_cast<float>(rng.uniform(0.0, 2.5));
        // left|centre edge at x = -1.25, z = -1.25; centre|right edge at x = +1.25, z = -1.25.
        const struct {
            int a, b;
            vec3 point;
        } edges[] = {{0, 1, vec3(-1.25f, h, -1.25f)}, {1, 2, vec3(1.25f, h, -1.25f)}};
        for (const auto& e : edges) {
            const auto pa = project_to_pixel(views[static_cast<std::size_t>(e.a)], e.point);
            const auto pb = project_to_pixel(views[static_cast<std::size_t>(e.b)], e.point);
            ASSERT_TRUE(pa && pb);
            const PixelRect& ra = views[static_cast<std::size_t>(e.a)].viewport;
            const PixelRect& rb = views[static_cast<std::size_t>(e.b)].viewport;
            // On wall a's right border and wall b's left border, at the same height.
            ASSERT_NEAR(pa->x, static_cast<float>(ra.x + static_cast<std::int32_t>(ra.width)), 0.5f) << "eye " << i;
            ASSERT_NEAR(pb->x, static_cast<float>(rb.x), 0.5f) << "eye " << i;
            ASSERT_NEAR(pa->y, pb->y, 0.5f) << "eye " << i;
            ASSERT_NEAR(pa->y, (1.0f - h / 2.5f) * 768.0f, 0.5f) << "eye " << i;
        }
    }
}

// (b) Any point in front of the eye is drawn on the wall its eye ray hits, at the hit.
TEST(CaveRig, PointsAreDrawnWhereTheirEyeRayHitsTheWall) {
    const DisplayConfig d = kassel();
    Pcg32 rng = Pcg32::from_seed(5);
    int checked = 0;
    for (int i = 0; i < 1000; ++i) {
        const HeadPose head{random_eye(rng), quat(1, 0, 0, 0)};
        const auto views = rig_views(d, head, RigMode::tracked);
        // A random point anywhere around the CAVE (inside or beyond the walls).
        const vec3 point(static_cast<float>(rng.uniform(-6, 6)), static_cast<float>(rng.uniform(-1, 4)), static_cast<float>(rng.uniform(-6, 3)));
        for (std::size_t s = 0; s < d.screens.size(); ++s) {
            const auto hit = ray_hit_pixel(d.screens[s], head.position, point);
            if (!hit) continue;
            const PixelRect& r = d.screens[s].viewport;
            if (hit->x < static_cast<float>(r.x) || hit->x > static_cast<float>(r.x + static_cast<std::int32_t>(r.width)) || hit->y < 0.0f ||
                hit->y > static_cast<float>(r.height)) {
                continue;  // the ray passes beside this wall
            }
            const auto drawn = project_to_pixel(views[s], point);
            ASSERT_TRUE(drawn) << "eye " << i;
            ASSERT_NEAR(drawn->x, hit->x, 0.5f) << "eye " << i << " wall " << d.screens[s].name;
            ASSERT_NEAR(drawn->y, hit->y, 0.5f) << "eye " << i << " wall " << d.screens[s].name;
            ++checked;
        }
    }
    EXPECT_GT(checked, 300);
}

TEST(CaveRig, StereoPairsSeparateTheEyesAlongTheHeadsRightAxis) {
    DisplayConfig d = kassel();
    d.stereo = StereoMode::pairs;
    const HeadPose head{vec3(0.2f, 1.6f, 0.1f), glm::angleAxis(glm::radians(30.0f), vec3(0, 1, 0))};
    const auto views = rig_views(d, head, RigMode::tracked);
    ASSERT_EQ(views.size(), 6u);
    EXPECT_EQ(views[0].eye, Eye::left);
    EXPECT_EQ(views[3].eye, Eye::right);
    EXPECT_EQ(views[0].image, 0u);
    EXPECT_EQ(views[5].image, 1u);
    const vec3 separation = views[3].eye_position - views[0].eye_position;
    EXPECT_NEAR(glm::length(separation), 0.065f, 1e-6f);
    EXPECT_NEAR(glm::dot(glm::normalize(separation), head.orientation * vec3(1, 0, 0)), 1.0f, 1e-6f);
}

TEST(CaveRig, PackedStereoSplitsEachScreensViewport) {
    DisplayConfig d = kassel();
    d.stereo = StereoMode::side_by_side;
    auto views = rig_views(d, {d.default_head, quat(1, 0, 0, 0)}, RigMode::tracked);
    ASSERT_EQ(views.size(), 6u);
    EXPECT_EQ(views[0].viewport.x, 128);
    EXPECT_EQ(views[0].viewport.width, 384u);
    EXPECT_EQ(views[3].viewport.x, 128 + 384);  // right eye, same screen
    EXPECT_EQ(views[3].image, 0u);
    d.stereo = StereoMode::top_bottom;
    views = rig_views(d, {d.default_head, quat(1, 0, 0, 0)}, RigMode::tracked);
    EXPECT_EQ(views[4].viewport.y, 384);
    EXPECT_EQ(views[4].viewport.height, 384u);
    d.stereo = StereoMode::anaglyph;
    views = rig_views(d, {d.default_head, quat(1, 0, 0, 0)}, RigMode::tracked);
    EXPECT_EQ(views[4].image, 1u);
    EXPECT_EQ(stereo_output(StereoMode::anaglyph), StereoOutput::anaglyph);
}

TEST(CaveRig, AnyScreenAtAnyAngleWorks) {
    // A floor and a tilted screen: the ray property holds for them too.
    const DisplayConfig d = parse_display_config(parse_json(R"({"output": {"width": 400, "height": 200}, "screens": [
        {"name": "floor", "lower_left": [-1, 0, 1], "lower_right": [1, 0, 1], "upper_left": [-1, 0, -1], "viewport": [0, 0, 200, 200]},
        {"name": "tilted", "lower_left": [-1, 0.5, -1.5], "lower_right": [1, 0.5, -1.5], "upper_left": [-1, 2.2, -0.9], "viewport": [200, 0, 200, 200]}]})",
                                                            "rig.json"));
    Pcg32 rng = Pcg32::from_seed(6);
    int checked = 0;
    for (int i = 0; i < 1000; ++i) {
        const vec3 eye(static_cast<float>(rng.uniform(-0.5, 0.5)), static_cast<float>(rng.uniform(1.0, 1.9)),
                       static_cast<float>(rng.uniform(-0.3, 0.8)));
        const auto views = rig_views(d, {eye, quat(1, 0, 0, 0)}, RigMode::tracked);
        const vec3 point(static_cast<float>(rng.uniform(-3, 3)), static_cast<float>(rng.uniform(-2, 1)), static_cast<float>(rng.uniform(-4, 2)));
        for (std::size_t s = 0; s < 2; ++s) {
            const auto hit = ray_hit_pixel(d.screens[s], eye, point);
            const PixelRect& r = d.screens[s].viewport;
            if (!hit || hit->x < static_cast<float>(r.x) || hit->x > static_cast<float>(r.x) + 200.0f || hit->y < 0.0f || hit->y > 200.0f) continue;
            const auto drawn = project_to_pixel(views[s], point);
            ASSERT_TRUE(drawn);
            ASSERT_NEAR(drawn->x, hit->x, 0.5f);
            ASSERT_NEAR(drawn->y, hit->y, 0.5f);
            ++checked;
        }
    }
    EXPECT_GT(checked, 100);
}

TEST(DisplayConfig, ScaledKeepsTheLayoutProportions) {
    const DisplayConfig small = kassel().scaled(0.25);
    EXPECT_EQ(small.width, 768u);
    EXPECT_EQ(small.height, 192u);
    EXPECT_EQ(small.screens[0].viewport.x, 32);
    EXPECT_EQ(small.screens[1].viewport.x, 288);
    EXPECT_EQ(small.screens[2].viewport.width, 192u);
}

}  // namespace cave
