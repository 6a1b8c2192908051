#pragma once
// A small line-chart writer for the study plots `cave mirror-plan` makes: one polyline per
// series over a shared x axis, nice ticks, a legend, and points a series has no value for
// (invalid configurations) marked with a cross in a band under the x axis. Plain SVG 1.1,
// so any browser or `rsvg-convert` shows it.
#include <optional>
#include <string>
#include <vector>

namespace cave {

struct ChartSeries {
    std::string label;
    std::vector<std::optional<double>> y;  // aligned with LineChart::x; nullopt: no valid value there
};

struct LineChart {
    std::string title;
    std::string x_label;
    std::string y_label;
    std::vector<double> x;
    std::vector<ChartSeries> series;
    std::string missing_label = "invalid";  // legend text for the crosses
};

std::string render_svg(const LineChart& chart);

// Tick positions covering [lo, hi] with a 1/2/5 x 10^k step, about `target` of them.
std::vector<double> nice_ticks(double lo, double hi, int target = 6);

}  // namespace cave
