#pragma once
// Camera-based projector calibration by structured light: the Gray-code patterns a projector
// casts, their decoding from a camera's photographs (each pattern beside its inverse, so the
// walls' colour and the room's light cancel), and from the decoded correspondence the
// projector's warp -- so that, seen from the camera at the sweet spot, the content shows
// undistorted in a rectangle of the camera's image -- and, for projectors that overlap, the
// blend that makes their light sum to one. What VIOSO and Scalable sell, in the open; the
// same code takes real photographs (cave calibrate-projector).
#include <cstdint>
#include <span>
#include <vector>

#include "cave/core/image_rgba8.hpp"
#include "cave/warp/correction.hpp"

namespace cave {

// The patterns for a projector of width x height: 0 all white, 1 all black, then per column
// bit (most significant first) the pattern and its inverse, then likewise per row bit.
struct GrayCodeSet {
    std::uint32_t width = 0, height = 0;
    std::uint32_t column_bits = 0, row_bits = 0;
    std::size_t count() const { return 2 + 2 * (column_bits + row_bits); }
};
GrayCodeSet gray_code_set(std::uint32_t width, std::uint32_t height);
// The projector's image for pattern `index`.
ImageRgba8 gray_code_pattern(const GrayCodeSet& set, std::size_t index);

// Per camera pixel, the projector pixel it saw (-1: none -- not lit, or too little contrast).
struct DecodedMap {
    std::uint32_t width = 0, height = 0;  // the camera's
    std::vector<std::int32_t> column, row;
    bool lit(std::size_t i) const { return column[i] >= 0; }
};
// `photos`: the camera's pictures of the set's patterns, in its order. A pixel is decoded
// where white and black differ by `min_contrast` (8-bit levels), each bit the brighter of
// pattern and inverse.
DecodedMap decode_gray_code(const GrayCodeSet& set, std::span<const ImageRgba8> photos, int min_contrast = 24);

// A rectangle of the camera's image (pixels): where the content shows.
struct CameraRect {
    float x = 0, y = 0, width = 0, height = 0;
};
// The largest rectangle (found greedily) within the camera pixels every one of `maps` lights
// at least one of.
CameraRect covered_rect(std::span<const DecodedMap> maps);

// The projector's warp, a `columns` x `rows` grid over its output (edge to edge): each node
// the place in `content` (0..1) its light lands on, from a local affine fit of the decoded
// camera positions of the projector pixels around it; NaN where it lights nothing decoded.
WarpMap warp_from_gray_code(const DecodedMap& map, const GrayCodeSet& set, CameraRect content, std::uint32_t columns, std::uint32_t rows);
// Blend weights on the same grid for projector `self` of several that overlap: each one's
// distance (in the camera's image) to the edge of what it lights, normalised to sum to one.
BlendMask blend_from_gray_code(std::span<const DecodedMap> maps, std::size_t self, const WarpMap& warp, CameraRect content);

}  // namespace cave
