// The mirror display study (`cave mirror-plan`) reproduces the trends Marreiros & Smedby
// report in section 5 for their Figs. 4-8 -- the paper gives no numbers, so its sentences
// are the spec -- and writes well-formed CSV and SVG.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "cave/tools/mirror_plan.hpp"
#include "cave/visuals/svg_chart.hpp"

using namespace cave;

namespace {

const MirrorGeometry& at(const std::vector<MirrorPlanRow>& rows, float display, float mirror) {
    for (const MirrorPlanRow& r : rows)
        if (std::abs(r.display_width - display) < 1e-4f && std::abs(r.mirror_width - mirror) < 1e-4f) return r.geometry;
    throw std::runtime_error("no such row");
}

MirrorPlanOptions study() {
    MirrorPlanOptions o;
    o.display_widths = {0.3f, 0.5f, 0.8f};
    o.mirror_min = 0.35f;  // valid for all three displays from here on
    o.mirror_max = 1.0f;
    o.mirror_step = 0.05f;
    return o;
}

}  // namespace

TEST(MirrorPlan, SweepHasEveryPairInOrder) {
    const MirrorPlanOptions o = study();
    EXPECT_EQ(mirror_sizes(o).size(), 14u);
    const auto rows = run_mirror_plan(o);
    ASSERT_EQ(rows.size(), 3u * 14u);
    EXPECT_FLOAT_EQ(rows.front().display_width, 0.3f);
    EXPECT_FLOAT_EQ(rows.back().mirror_width, 1.0f);
    for (const MirrorPlanRow& r : rows) {
        ASSERT_TRUE(r.geometry.valid) << r.display_width << " " << r.mirror_width << ": " << r.geometry.why;
        EXPECT_LT(r.geometry.symmetry_error, 1e-4f);  // the optimisation found the symmetric window
    }
}

TEST(MirrorPlan, TrendsAsThePaperDescribesThem) {
    const MirrorPlanOptions o = study();
    const auto rows = run_mirror_plan(o);
    const auto mirrors = mirror_sizes(o);
    for (std::size_t d = 0; d < o.display_widths.size(); ++d) {
        const float display = o.display_widths[d];
        for (std::size_t k = 1; k < mirrors.size(); ++k) {
            const MirrorGeometry& a = at(rows, display, mirrors[k - 1]);
            const MirrorGeometry& b = at(rows, display, mirrors[k]);
            // Fig. 4: the left window grows with the mirror; Fig. 5: towards half the display.
            EXPECT_GT(b.left_window, a.left_window);
            EXPECT_LT(b.left_window, display * 0.5f);
            // Fig. 6: FoV F falls with the mirror size; Fig. 8: so does the window angle.
            EXPECT_LT(b.fov_front_deg, a.fov_front_deg);
            EXPECT_LT(b.window_angle_deg, a.window_angle_deg);
        }
        if (d == 0) continue;
        const float smaller = o.display_widths[d - 1];
        for (float m : mirrors) {
            const MirrorGeometry& small = at(rows, smaller, m);
            const MirrorGeometry& large = at(rows, display, m);
            // Fig. 4 and 5: a larger display has a larger left window, but a lower ratio.
            EXPECT_GT(large.left_window, small.left_window);
            EXPECT_LT(large.left_window / display, small.left_window / smaller);
            // Figs. 6-8: the FoVs and the window angle grow with the display.
            EXPECT_GT(large.fov_front_deg, small.fov_front_deg);
            EXPECT_GT(large.fov_behind_deg, small.fov_behind_deg);
            EXPECT_GT(large.window_angle_deg, small.window_angle_deg);
        }
    }
    // Fig. 7: FoV B has a maximum over the mirror size for a given display.
    MirrorPlanOptions fine;
    fine.display_widths = {0.5f};
    fine.mirror_min = 0.22f;
    fine.mirror_max = 1.0f;
    fine.mirror_step = 0.01f;
    const auto sweep = run_mirror_plan(fine);
    const auto peak = std::max_element(sweep.begin(), sweep.end(), [](const MirrorPlanRow& a, const MirrorPlanRow& b) {
        return a.geometry.fov_behind_deg < b.geometry.fov_behind_deg;
    });
    EXPECT_GT(peak - sweep.begin(), 0);
    EXPECT_LT(sweep.end() - peak, static_cast<long>(sweep.size()) - 1);
    EXPECT_GT(peak->geometry.fov_behind_deg, sweep.front().geometry.fov_behind_deg + 0.1f);
    EXPECT_GT(peak->geometry.fov_behind_deg, sweep.back().geometry.fov_behind_deg + 1.0f);
}

TEST(MirrorPlan, SmallMirrorsAreInvalidAndSayWhy) {
    MirrorPlanOptions o;
    o.display_widths = {0.8f};
    o.mirror_min = 0.1f;
    o.mirror_max = 0.4f;
    o.mirror_step = 0.01f;
    const auto rows = run_mirror_plan(o);
    EXPECT_FALSE(rows.front().geometry.valid);
    EXPECT_TRUE(rows.back().geometry.valid);
    // Valid set-ups form one run at the large-mirror end ("lines start at higher values").
    bool seen_valid = false;
    for (const MirrorPlanRow& r : rows) {
        if (seen_valid) {
            EXPECT_TRUE(r.geometry.valid) << r.mirror_width;
        }
        seen_valid = seen_valid || r.geometry.valid;
        if (!r.geometry.valid) {
            EXPECT_GT(std::string(r.geometry.why).size(), 10u);
        }
    }
    const std::string csv = mirror_plan_csv(rows);
    EXPECT_EQ(csv.rfind("display_width_m,mirror_width_m,valid,left_window_m,", 0), 0u);
    EXPECT_NE(csv.find("0.800,0.100,0,"), std::string::npos);
}

TEST(SvgChart, TicksAndMissingPoints) {
    const auto t = nice_ticks(0.13, 0.97);
    ASSERT_GE(t.size(), 3u);
    EXPECT_LE(t.front(), 0.13);
    EXPECT_GE(t.back(), 0.97);
    EXPECT_NEAR(t[1] - t[0], 0.2, 1e-12);
    LineChart c;
    c.title = "a < b & c";
    c.x = {1, 2, 3, 4};
    c.series = {{"one", {std::nullopt, 2.0, 3.0, 5.0}}, {"two", {1.0, std::nullopt, 2.0, 2.5}}};
    const std::string svg = render_svg(c);
    EXPECT_EQ(svg.rfind("<svg ", 0), 0u);
    EXPECT_NE(svg.find("a &lt; b &amp; c"), std::string::npos);
    const auto count = [&](const std::string& what) {
        std::size_t n = 0;
        for (auto p = svg.find(what); p != std::string::npos; p = svg.find(what, p + 1)) ++n;
        return n;
    };
    EXPECT_EQ(count("<polyline"), 3u);  // "two" is broken in two by its gap
    EXPECT_EQ(count("l5 5m0 -5l-5 5"), 3u);  // two crosses and the legend's
    EXPECT_NE(svg.find("</svg>"), std::string::npos);
}
