#pragma once
// A projector's geometry correction and edge blend for one screen, as camera-based
// calibration (or a site's own tools) measure them. Two maps over the projector's output --
// the screen's region of the output image, W x H pixels -- both sampled bilinearly:
// - the warp: a grid of columns x rows points spanning the region edge to edge (point (0, 0)
//   at its top-left corner, point (columns-1, rows-1) at its bottom-right one), each the
//   place in the screen's drawn image, normalised (0..1 from its top-left), whose colour
//   that output position shows; NaN where it shows nothing (black);
// - the blend: a weight in linear light (0..1) per point of its own grid, so that where two
//   projectors overlap, their weights sum to one.
// The same correction is applied on the CPU here (the reference, `cave warp-check`) and by
// the renderer's GPU pass after a wall is drawn.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "cave/core/image_rgba8.hpp"
#include "cave/core/math.hpp"

namespace cave {

struct WarpMap {
    std::uint32_t columns = 0, rows = 0;
    std::vector<vec2> points;  // row-major from the top-left; NaN: nothing shown there
    // The points as a texture's texels, centred at (i + 0.5) / columns (MPCDI's PFM), not
    // spanning the region edge to edge (the JSON grid).
    bool texel_centres = false;
    // Where the output position (s, t) (0..1 over the region) takes its colour from (NaN: none).
    vec2 at(float s, float t) const;
};

struct BlendMask {
    std::uint32_t columns = 0, rows = 0;
    std::vector<float> weights;  // row-major from the top-left, linear light, 0..1
    bool texel_centres = false;  // as WarpMap's
    float at(float s, float t) const;
};

struct ScreenCorrection {
    std::optional<WarpMap> warp;  // none: the image as drawn
    std::optional<BlendMask> blend;  // none: every weight 1
    // MPCDI's beta map: a black level b raised where projectors overlap, shown as
    // colour * weight * (1 - b) + b (linear light); none: 0.
    std::optional<BlendMask> black_level;
    std::string source;  // the file it came from, for messages
};

// The identity: each output position shows the same place of the image.
WarpMap identity_warp(std::uint32_t columns = 2, std::uint32_t rows = 2);

// The screen's drawn image (its viewport, `image`) as the projector must show it: each output
// pixel's centre through the warp to a place in the image, sampled bilinearly in linear
// light, times the blend weight. `width` x `height`: the projector's output (usually the
// image's size). An output pixel whose warp lands exactly on a pixel centre with weight 1
// keeps that pixel's value, so the identity gives the image back bit for bit.
ImageRgba8 correct_image(const ScreenCorrection& correction, const ImageRgba8& image, std::uint32_t width, std::uint32_t height);

// A test pattern for aligning projectors: a grid of lines every `cell` pixels, crosshairs
// at the centre and the four quarter points, and colour ramps (red, green, blue, grey)
// across the middle band.
ImageRgba8 make_test_pattern(std::uint32_t width, std::uint32_t height, std::uint32_t cell = 64);
// The pattern's crosshair centres (pixel coordinates, centres at +0.5).
std::vector<vec2> test_pattern_crosshairs(std::uint32_t width, std::uint32_t height);

}  // namespace cave
