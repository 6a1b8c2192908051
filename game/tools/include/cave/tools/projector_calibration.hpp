#pragma once
// cave calibrate-projector's procedure, from photographs (simulated or real) to each
// projector's warp and blend, and the check of the result seen from the camera:
// 1. each projector in turn shows the Gray-code patterns (engine/warp's structured_light),
//    the camera at the sweet spot photographs each -- PHOTOS/p<K>-<NN>.png;
// 2. the photographs are decoded into camera pixel -> projector pixel;
// 3. the content goes in the largest rectangle of the camera's image that the projectors
//    light; each projector's warp sends its pixels to where their light lands in it, and
//    where projectors overlap, their blends share it.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "cave/warp/structured_light.hpp"

namespace cave {

struct ProjectorCalibration {
    CameraRect content;  // in the camera's image
    std::vector<ScreenCorrection> projectors;  // warp (and blend, several projectors), in order
    std::vector<std::uint32_t> decoded_pixels;  // camera pixels each projector's photographs decoded
};

// From the photographs in `photos` (p<K>-<NN>.png for projectors K = 0..count-1, patterns NN
// of `sets[K]`). The warp is a `columns` x `rows` grid. Throws std::runtime_error naming a
// missing or unreadable photograph.
ProjectorCalibration calibrate_from_photos(const std::filesystem::path& photos, const std::vector<GrayCodeSet>& sets, std::uint32_t columns,
                                           std::uint32_t rows);
std::string photo_name(std::size_t projector, std::size_t pattern);

// A grid of straight lines (white on black) over the content at `width` x `height`: every
// eighth of the way across and down, `thickness` pixels wide.
ImageRgba8 straight_grid(std::uint32_t width, std::uint32_t height, std::uint32_t thickness = 4);

// How straight the grid's lines came out in the camera's photograph of it, within `content`:
// each line's centre found row by row (column by column), a straight line fitted to those
// centres, the largest distance of a centre from its line (px); and the largest distance
// from where the line should be (px).
struct Straightness {
    double worst_px = 0.0, worst_offset_px = 0.0;
    std::size_t lines = 0, samples = 0;
};
Straightness measure_straightness(const ImageRgba8& photo, CameraRect content);

// (brightest - darkest) / mean of the light within `content`, `margin` pixels in from its edges.
double light_spread(const ImageRgba8& photo, CameraRect content, float margin);

}  // namespace cave
