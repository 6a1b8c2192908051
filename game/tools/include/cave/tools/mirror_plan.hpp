#pragma once
// The mirror stereo display study of Marreiros & Smedby (section 4, Figs. 4-8): sweep the
// horizontal display size and the mirror size; for each pair find the left window that
// makes the stereo region symmetric and report it, its ratio to the display width, the
// stereo region's fields of view in front of and behind the window, and the angle between
// the left and reflected right windows. Invalid set-ups are kept, with the reason.
#include <filesystem>
#include <string>
#include <vector>

#include "cave/display/mirror.hpp"

namespace cave {

struct MirrorPlanOptions {
    std::vector<float> display_widths{0.30f, 0.40f, 0.50f, 0.60f, 0.70f, 0.80f};
    float mirror_min = 0.10f, mirror_max = 1.00f, mirror_step = 0.01f;
    MirrorSetup base;  // ipd, nose distance, display height; widths are swept
};

struct MirrorPlanRow {
    float display_width = 0;
    float mirror_width = 0;
    MirrorGeometry geometry;
};

std::vector<float> mirror_sizes(const MirrorPlanOptions& options);
std::vector<MirrorPlanRow> run_mirror_plan(const MirrorPlanOptions& options);

// mirror_plan.csv: one line per (display, mirror), invalid ones with `valid` 0 and a reason.
std::string mirror_plan_csv(const std::vector<MirrorPlanRow>& rows);

// Writes mirror_plan.csv and the five figures (fig4_left_window.svg ... fig8_window_angle.svg)
// into `dir` (created); returns the paths written.
std::vector<std::filesystem::path> write_mirror_plan(const std::filesystem::path& dir, const MirrorPlanOptions& options,
                                                     const std::vector<MirrorPlanRow>& rows);

}  // namespace cave
