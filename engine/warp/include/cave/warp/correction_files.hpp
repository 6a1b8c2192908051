#pragma once
// Where a screen's correction comes from: the project's JSON grid, or a VESA MPCDI 2.0
// export (what VIOSO, Scalable and other calibration tools write) -- its mpcdi.xml with,
// per region, a geometryWarpFile (PFM) and an alphaMap (PNG, with its embedded gamma).
// Every error is a ConfigError naming the file and the field.
#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "cave/display/display_config.hpp"
#include "cave/warp/correction.hpp"

namespace cave {

// {"warp": {"columns": C, "rows": R, "points": [[u, v] or null, ...]},
//  "blend": {"columns": C, "rows": R, "weights": [w, ...]}} -- both optional, grids row-major
// from the top-left, at least 2 x 2.
ScreenCorrection load_correction_json(const std::filesystem::path& file);
void write_correction_json(const std::filesystem::path& file, const ScreenCorrection& correction);

// A Portable Float Map: "PF" (3 channels) or "Pf" (1), width, height, scale (negative:
// little-endian), rows bottom to top in the file; here rows top to bottom.
struct FloatImage {
    std::uint32_t width = 0, height = 0, channels = 0;
    std::vector<float> values;  // rows top to bottom, channels interleaved
};
FloatImage read_pfm(const std::filesystem::path& file);
void write_pfm(const std::filesystem::path& file, const FloatImage& image);

// An MPCDI 2.0 export, 2d profile: the correction of every region, by region id.
struct MpcdiRegion {
    std::string id;
    std::uint32_t width = 0, height = 0;  // the projector's output (Xresolution x Yresolution)
    ScreenCorrection correction;
};
// `path`: the mpcdi.xml, or the folder holding it (an .mpcdi archive unzipped).
std::map<std::string, MpcdiRegion> load_mpcdi(const std::filesystem::path& path);
// Writes mpcdi.xml, REGION.pfm and REGION_alpha.png into `folder` (2d profile; the warp and
// the alpha map one texel per projector pixel, the alpha map 8-bit at gamma 2.2).
void write_mpcdi(const std::filesystem::path& folder, const std::vector<MpcdiRegion>& regions);

// Every screen's correction the display names ("correction" in its screens), by screen name.
std::map<std::string, ScreenCorrection> load_screen_corrections(const DisplayConfig& display);

}  // namespace cave
