// `cave calibrate-projector`: each projector's warp (and, where several overlap, blend) from
// a camera's photographs of Gray-code patterns -- simulated (a virtual rig: a curved screen,
// projectors behind the sweet spot, the camera at it) or real -- written as the project's
// JSON grid and as an MPCDI 2.0 export, and checked: a straight grid sent through the result
// must come out straight in the camera's view.
#include <cstdio>
#include <fstream>
#include <iostream>

#include "cave/core/config.hpp"
#include "cave/options/args.hpp"
#include "cave/render/image.hpp"
#include "cave/tools/projector_calibration.hpp"
#include "cave/tools/projector_rig.hpp"
#include "cave/tools/tool_commands.hpp"
#include "cave/warp/correction_files.hpp"

namespace cave {

namespace {

constexpr const char* calibrate_projector_usage = R"(usage: cave calibrate-projector --simulate [--projectors 1|2] --out DIR [options]
       cave calibrate-projector --photos DIR --projector WxH[,WxH...] --out DIR [options]
       cave calibrate-projector --patterns WxH --out DIR

Camera-based projector calibration by structured light. Each projector in turn shows the
Gray-code patterns (--patterns writes them: DIR/NN.png, shown full screen in order) and a
camera at the sweet spot photographs each: PHOTOS/p<K>-<NN>.png for projector K. From the
photographs: every camera pixel's projector pixel; the content's place, the largest
rectangle of the camera's image the projectors light; each projector's warp, sending its
pixels to where their light lands there, and with several projectors the blend that shares
their overlap. Written as DIR/projector-K.json (the JSON grid: "correction" in a display's
screen) and DIR/mpcdi/ (an MPCDI 2.0 export, regions projector-K), with DIR/report.json.

--simulate photographs a virtual rig instead (a cylinder segment of 2.5 m radius, one
projector behind the sweet spot or two side by side overlapping in the middle, a 480x270
camera at the sweet spot): DIR/photos/, then calibrates from those files as from real ones,
and checks the result -- a straight grid through each projector's warp and blend, as the
camera sees it (DIR/check.png): how far its lines are from straight (must be under 1 px).

options:
  --grid CxR       the warp's grid (default 33x21)
  --json           print the report
  -h, --help       this text
)";

std::vector<GrayCodeSet> parse_projectors(const std::string& text) {
    std::vector<GrayCodeSet> sets;
    std::size_t at = 0;
    while (at <= text.size()) {
        const std::size_t comma = text.find(',', at);
        const std::string one = text.substr(at, comma == std::string::npos ? std::string::npos : comma - at);
        unsigned w = 0, h = 0;
        char tail = 0;
        if (std::sscanf(one.c_str(), "%ux%u%c", &w, &h, &tail) != 2 || w < 2 || h < 2 || w > 16384 || h > 16384)
            throw cli::UsageError("--projector expects WIDTHxHEIGHT[,WIDTHxHEIGHT...], got '" + text + "'");
        sets.push_back(gray_code_set(w, h));
        if (comma == std::string::npos) break;
        at = comma + 1;
    }
    return sets;
}

}  // namespace

int cmd_calibrate_projector(const std::vector<std::string>& argv) {
    const cli::Args args(argv, {{"photos", "projector", "projectors", "patterns", "out", "grid"}, {"help", "json", "simulate"}, 0});
    if (args.flag("help")) {
        std::cout << calibrate_projector_usage;
        return 0;
    }
    const auto out_arg = args.value("out");
    if (!out_arg) throw cli::UsageError("calibrate-projector needs --out DIR");
    const std::filesystem::path out(*out_arg);
    std::filesystem::create_directories(out);
    if (auto patterns = args.value("patterns")) {
        const GrayCodeSet set = parse_projectors(*patterns).front();
        for (std::size_t i = 0; i < set.count(); ++i) {
            char name[16];
            std::snprintf(name, sizeof name, "%02zu.png", i);
            write_png(out / name, gray_code_pattern(set, i));
        }
        std::cout << "cave calibrate-projector: " << set.count() << " patterns in " << out.string() << "\n";
        return 0;
    }
    const bool simulate = args.flag("simulate");
    if (simulate == args.value("photos").has_value()) throw cli::UsageError("give --simulate or --photos DIR (with --projector WxH)");
    std::uint32_t columns = 33, rows = 21;
    if (auto grid = args.value("grid")) {
        char tail = 0;
        if (std::sscanf(grid->c_str(), "%ux%u%c", &columns, &rows, &tail) != 2 || columns < 2 || rows < 2 || columns > 4096 || rows > 4096)
            throw cli::UsageError("--grid expects COLUMNSxROWS, 2 to 4096 each, got '" + *grid + "'");
    }
    std::filesystem::path photos;
    std::vector<GrayCodeSet> sets;
    ProjectorRig rig;
    if (simulate) {
        const auto count = static_cast<std::size_t>(args.integer_or("projectors", 1, 1, 2));
        rig = simulated_rig(count);
        photos = out / "photos";
        std::filesystem::create_directories(photos);
        for (std::size_t k = 0; k < rig.projectors.size(); ++k) {
            sets.push_back(gray_code_set(rig.projectors[k].width, rig.projectors[k].height));
            std::vector<ImageRgba8> shown(rig.projectors.size());  // the others dark
            for (std::size_t i = 0; i < sets[k].count(); ++i) {
                shown[k] = gray_code_pattern(sets[k], i);
                write_png(photos / photo_name(k, i), photograph(rig, shown));
            }
        }
    } else {
        if (!args.value("projector")) throw cli::UsageError("--photos needs --projector WxH[,WxH...]: each projector's resolution");
        photos = *args.value("photos");
        sets = parse_projectors(*args.value("projector"));
    }
    const ProjectorCalibration c = calibrate_from_photos(photos, sets, columns, rows);  // runtime_error: a photograph missing

    std::vector<MpcdiRegion> regions;
    Json projectors = Json::array();
    for (std::size_t k = 0; k < c.projectors.size(); ++k) {
        const std::filesystem::path file = out / ("projector-" + std::to_string(k) + ".json");
        write_correction_json(file, c.projectors[k]);
        regions.push_back({"projector-" + std::to_string(k), sets[k].width, sets[k].height, c.projectors[k]});
        projectors.push_back(
            {{"width", sets[k].width}, {"height", sets[k].height}, {"decoded_pixels", c.decoded_pixels[k]}, {"correction", file.string()}});
    }
    write_mpcdi(out / "mpcdi", regions);
    Json report = {{"projectors", projectors},
                   {"content", {{"x", c.content.x}, {"y", c.content.y}, {"width", c.content.width}, {"height", c.content.height}}},
                   {"mpcdi", (out / "mpcdi").string()}};
    if (simulate) {
        // The check: a straight grid over the content, through each projector's correction, photographed.
        const ImageRgba8 grid =
            straight_grid(static_cast<std::uint32_t>(std::lround(c.content.width)), static_cast<std::uint32_t>(std::lround(c.content.height)));
        std::vector<ImageRgba8> shown;
        for (std::size_t k = 0; k < c.projectors.size(); ++k) shown.push_back(correct_image(c.projectors[k], grid, sets[k].width, sets[k].height));
        const ImageRgba8 photo = photograph(rig, shown);
        write_png(out / "check.png", photo);
        const Straightness s = measure_straightness(photo, c.content);
        // And white through every projector's warp and blend: even light over the content,
        // the overlap no brighter than the rest.
        ImageRgba8 white = grid;
        std::fill(white.pixels.begin(), white.pixels.end(), std::uint8_t{255});
        std::vector<ImageRgba8> lit;
        for (std::size_t k = 0; k < c.projectors.size(); ++k) lit.push_back(correct_image(c.projectors[k], white, sets[k].width, sets[k].height));
        const ImageRgba8 even = photograph(rig, lit);
        write_png(out / "check-white.png", even);
        report["check"] = {{"photo", (out / "check.png").string()},
                           {"straightness_px", s.worst_px},
                           {"offset_px", s.worst_offset_px},
                           {"lines", s.lines},
                           {"samples", s.samples},
                           {"white_spread", light_spread(even, c.content, 6.0f)}};
    }
    std::ofstream(out / "report.json") << report.dump(2) << "\n";
    if (args.flag("json")) {
        std::cout << report.dump(2) << "\n";
    } else {
        std::cout << "cave calibrate-projector: " << c.projectors.size() << " projector(s), content " << c.content.width << "x" << c.content.height
                  << " at " << c.content.x << "," << c.content.y << " of the camera's image; " << (out / "projector-0.json").string() << " ...\n";
        if (report.contains("check"))
            std::cout << "  check: the grid's lines within " << report["check"]["straightness_px"].get<double>() << " px of straight, "
                      << report["check"]["offset_px"].get<double>() << " px of their places (" << (out / "check.png").string() << ")\n";
    }
    return 0;
}

}  // namespace cave
