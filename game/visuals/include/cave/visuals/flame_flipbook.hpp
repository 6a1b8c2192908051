#pragma once
// Flames as a flip-book: an atlas of frames of one flame licking upward, made from noise
// (no downloaded texture), looping seamlessly. `cave make-textures` writes it at build time
// (build/content/textures/flames.png, as the sounds are made); the fire's sprites play it.
//
// Each frame: a teardrop of flame whose outline and inside are pushed about by turbulence
// (fractal value noise, rising with the hot gas), bright at its base and fading to its tips,
// coloured along a flame's ramp -- white-yellow core, orange, deep red -- with alpha that
// falls to zero well inside the frame's edge, so a sprite never shows its square. The noise
// is periodic in its vertical axis and scrolls by one period over the loop: the last frame
// runs on into the first.
#include <cstdint>

#include "cave/render/image.hpp"
#include "cave/scene/assets.hpp"

namespace cave {

struct FlameFlipbookSpec {
    std::uint32_t columns = 8, rows = 8;  // frames across and down the atlas, played row by row
    std::uint32_t frame_size = 64;  // pixels, square
    std::uint64_t seed = 1;
    double fps = 24;  // the speed it was drawn for (the sprites may play it faster or slower)
    std::uint32_t frames() const { return columns * rows; }
};

ImageRgba8 make_flame_flipbook(const FlameFlipbookSpec& spec);

// The flip-book as a texture asset: the one the build wrote beside the program
// (build/content/textures/flames.png, when its flames.json says this layout), else made now
// (the same pixels: the noise is the seed's).
TextureHandle add_flame_flipbook(AssetStore& assets, const FlameFlipbookSpec& spec = {});

// One frame of the atlas, for tests and tools.
ImageRgba8 flipbook_frame(const ImageRgba8& atlas, const FlameFlipbookSpec& spec, std::uint32_t frame);

}  // namespace cave
