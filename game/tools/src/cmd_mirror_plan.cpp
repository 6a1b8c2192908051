#include <cstdio>
#include <iostream>

#include "cave/options/args.hpp"
#include "cave/tools/tool_commands.hpp"
#include "cave/tools/mirror_plan.hpp"

namespace cave {

namespace {
constexpr const char* mirror_plan_usage = R"(usage: cave mirror-plan --out DIR [options]

Reproduces Marreiros & Smedby's study of the mirror stereo display: for a sweep of
horizontal display sizes and mirror sizes, the left window that makes the stereo region
symmetric, its ratio to the display width, the stereo region's field of view in front of
(FoV F) and behind (FoV B) the window, and the angle between the left and the reflected
right windows. Writes DIR/mirror_plan.csv and the paper's Figs. 4-8 as SVG
(fig4_left_window.svg, fig5_left_window_ratio.svg, fig6_fov_front.svg, fig7_fov_behind.svg,
fig8_window_angle.svg); invalid set-ups are kept in the CSV with the reason and crossed
in the plots.

options:
  --out DIR              output directory (created)
  --displays LIST        horizontal display sizes in metres (default 0.3,0.4,0.5,0.6,0.7,0.8)
  --mirrors MIN,MAX,STEP mirror horizontal sizes in metres (default 0.1,1.0,0.01)
  --ipd M                interpupillary distance (default 0.065)
  --nose-distance M      eyes to the mirror's back edge (default 0.08)
  -h, --help             this text
)";
}  // namespace

int cmd_mirror_plan(const std::vector<std::string>& argv) {
    const cli::Args args(argv, {{"out", "displays", "mirrors", "ipd", "nose-distance"}, {"help"}, 0});
    if (args.flag("help")) {
        std::cout << mirror_plan_usage;
        return 0;
    }
    const auto out = args.value("out");
    if (!out) throw cli::UsageError("--out DIR is required");
    MirrorPlanOptions o;
    if (auto displays = args.number_list("displays", 0.05, 5.0)) {
        o.display_widths.clear();
        for (double d : *displays) o.display_widths.push_back(static_cast<float>(d));
    }
    if (auto mirrors = args.number_list("mirrors", 0.001, 10.0)) {
        if (mirrors->size() != 3 || (*mirrors)[1] < (*mirrors)[0]) throw cli::UsageError("--mirrors expects MIN,MAX,STEP with MIN <= MAX");
        o.mirror_min = static_cast<float>((*mirrors)[0]);
        o.mirror_max = static_cast<float>((*mirrors)[1]);
        o.mirror_step = static_cast<float>((*mirrors)[2]);
        if ((o.mirror_max - o.mirror_min) / o.mirror_step > 10000.0f) throw cli::UsageError("--mirrors: more than 10,000 steps");
    }
    o.base.ipd = static_cast<float>(args.number_or("ipd", o.base.ipd, 0.03, 0.1));
    o.base.nose_distance = static_cast<float>(args.number_or("nose-distance", o.base.nose_distance, 0.0, 1.0));

    const auto rows = run_mirror_plan(o);
    const auto written = write_mirror_plan(*out, o, rows);

    // A summary per display: where valid set-ups start, and the paper's recommended mirror
    // (as wide as the display) when it is in the sweep.
    std::printf("%-9s %-12s %-34s\n", "display", "valid from", "at mirror = display: left window, ratio, FoV F/B, angle");
    for (float display : o.display_widths) {
        const MirrorPlanRow* first = nullptr;
        const MirrorPlanRow* same = nullptr;
        for (const MirrorPlanRow& r : rows) {
            if (r.display_width != display) continue;
            if (!first && r.geometry.valid) first = &r;
            if (r.geometry.valid && std::abs(r.mirror_width - display) < o.mirror_step * 0.5f) same = &r;
        }
        char from[32] = "none";
        if (first) std::snprintf(from, sizeof from, "%.3f m", static_cast<double>(first->mirror_width));
        std::printf("%.3f m  %-12s ", static_cast<double>(display), from);
        if (same) {
            const MirrorGeometry& g = same->geometry;
            std::printf("%.3f m, %.3f, %.1f/%.1f deg, %.1f deg\n", static_cast<double>(g.left_window), static_cast<double>(g.left_window / display),
                        static_cast<double>(g.fov_front_deg), static_cast<double>(g.fov_behind_deg), static_cast<double>(g.window_angle_deg));
        } else {
            std::printf("-\n");
        }
    }
    for (const auto& p : written) std::printf("wrote %s\n", p.string().c_str());
    return 0;
}

}  // namespace cave
