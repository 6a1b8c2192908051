#include "cave/tools/mirror_plan.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <optional>
#include <stdexcept>

#include "cave/visuals/svg_chart.hpp"

namespace cave {

std::vector<float> mirror_sizes(const MirrorPlanOptions& o) {
    std::vector<float> sizes;
    // Integer steps, so the sweep has the same points whatever the float rounding.
    const long count = std::lround(std::floor((o.mirror_max - o.mirror_min) / o.mirror_step + 1e-4f)) + 1;
    for (long i = 0; i < count; ++i) sizes.push_back(o.mirror_min + o.mirror_step * static_cast<float>(i));
    return sizes;
}

std::vector<MirrorPlanRow> run_mirror_plan(const MirrorPlanOptions& o) {
    std::vector<MirrorPlanRow> rows;
    for (float display : o.display_widths) {
        for (float mirror : mirror_sizes(o)) {
            MirrorSetup s = o.base;
            s.display_width = display;
            s.mirror_width = mirror;
            s.left_window.reset();  // the study is of the symmetric optimum
            rows.push_back({display, mirror, mirror_geometry(s)});
        }
    }
    return rows;
}

std::string mirror_plan_csv(const std::vector<MirrorPlanRow>& rows) {
    std::string out =
        "display_width_m,mirror_width_m,valid,left_window_m,left_window_ratio,fov_front_deg,fov_behind_deg,"
        "window_angle_deg,symmetry_error_mm,reason\n";
    char line[512];
    for (const MirrorPlanRow& r : rows) {
        const MirrorGeometry& g = r.geometry;
        if (g.valid) {
            std::snprintf(line, sizeof line, "%.3f,%.3f,1,%.5f,%.5f,%.3f,%.3f,%.3f,%.4f,\n", static_cast<double>(r.display_width),
                          static_cast<double>(r.mirror_width), static_cast<double>(g.left_window),
                          static_cast<double>(g.left_window / r.display_width), static_cast<double>(g.fov_front_deg),
                          static_cast<double>(g.fov_behind_deg), static_cast<double>(g.window_angle_deg),
                          static_cast<double>(g.symmetry_error * 1000.0f));
        } else {
            std::snprintf(line, sizeof line, "%.3f,%.3f,0,,,,,,,\"%s\"\n", static_cast<double>(r.display_width), static_cast<double>(r.mirror_width),
                          g.why);
        }
        out += line;
    }
    return out;
}

namespace {

void write_text(const std::filesystem::path& path, const std::string& text) {
    std::ofstream f(path, std::ios::binary);
    f << text;
    if (!f) throw std::runtime_error(path.string() + ": cannot write");
}

LineChart chart(const MirrorPlanOptions& o, const std::vector<MirrorPlanRow>& rows, std::string title, std::string y_label,
                const std::function<double(const MirrorPlanRow&)>& value) {
    LineChart c;
    c.title = std::move(title);
    c.x_label = "mirror horizontal size (m)";
    c.y_label = std::move(y_label);
    for (float m : mirror_sizes(o)) c.x.push_back(static_cast<double>(m));
    c.missing_label = "invalid set-up";
    std::size_t i = 0;
    for (float display : o.display_widths) {
        ChartSeries s;
        char label[64];
        std::snprintf(label, sizeof label, "display %.2f m", static_cast<double>(display));
        s.label = label;
        for (std::size_t k = 0; k < c.x.size(); ++k, ++i) {
            const MirrorPlanRow& r = rows.at(i);
            s.y.push_back(r.geometry.valid ? std::optional<double>(value(r)) : std::nullopt);
        }
        c.series.push_back(std::move(s));
    }
    return c;
}

}  // namespace

std::vector<std::filesystem::path> write_mirror_plan(const std::filesystem::path& dir, const MirrorPlanOptions& o,
                                                     const std::vector<MirrorPlanRow>& rows) {
    std::filesystem::create_directories(dir);
    std::vector<std::filesystem::path> written;
    const auto emit = [&](const char* name, const std::string& text) {
        write_text(dir / name, text);
        written.push_back(dir / name);
    };
    emit("mirror_plan.csv", mirror_plan_csv(rows));
    const auto f = [](float v) { return static_cast<double>(v); };
    emit("fig4_left_window.svg", render_svg(chart(o, rows, "Fig. 4: left viewing window size (symmetric stereo region)", "left window (m)",
                                                  [&](const MirrorPlanRow& r) { return f(r.geometry.left_window); })));
    emit("fig5_left_window_ratio.svg", render_svg(chart(o, rows, "Fig. 5: left window size / horizontal display size", "ratio",
                                                        [&](const MirrorPlanRow& r) { return f(r.geometry.left_window / r.display_width); })));
    emit("fig6_fov_front.svg", render_svg(chart(o, rows, "Fig. 6: FoV F, stereo region in front of the window", "FoV F (deg)",
                                                [&](const MirrorPlanRow& r) { return f(r.geometry.fov_front_deg); })));
    emit("fig7_fov_behind.svg", render_svg(chart(o, rows, "Fig. 7: FoV B, stereo region behind the window", "FoV B (deg)",
                                                 [&](const MirrorPlanRow& r) { return f(r.geometry.fov_behind_deg); })));
    emit("fig8_window_angle.svg", render_svg(chart(o, rows, "Fig. 8: angle between left and reflected right windows", "angle (deg)",
                                                   [&](const MirrorPlanRow& r) { return f(r.geometry.window_angle_deg); })));
    return written;
}

}  // namespace cave
