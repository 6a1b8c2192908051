#pragma once
// A display's frames as image files, the one place `cave run` and `cave render` turn a
// frame's eye images into files (docs/display.md). By the display's stereo output:
// - single: one image per frame, FILE (mono, and the modes that pack both eyes into one
//   image by their viewports: side_by_side, top_bottom, mirror);
// - two_images: the left eye to FILE-left.png, the right eye to FILE-right.png (pairs);
// - anaglyph, column_interleaved: both eyes composed into FILE (compose_anaglyph,
//   compose_column_interleaved), the left kept until the right arrives.
// The renderer draws the left eye's views as image 0 and the right eye's as image 1
// (views_of_image in cave/display/rig.hpp).
#include <cstdint>
#include <filesystem>
#include <vector>

#include "cave/display/display_config.hpp"
#include "cave/render/image.hpp"

namespace cave {

class StereoFrameWriter {
public:
    explicit StereoFrameWriter(StereoOutput output) : output_(output) {}
    StereoOutput output() const { return output_; }
    // Images drawn per frame: 2 for a pair or a composition, else 1.
    std::uint32_t eyes() const { return output_ == StereoOutput::single ? 1u : 2u; }

    // The files a frame named `file` becomes (two for a pair).
    std::vector<std::filesystem::path> files(const std::filesystem::path& file) const;
    // Takes image `eye` (0: left or mono, 1: right) of the frame named `file` and writes
    // what is complete; returns the files written (none while a composition waits for
    // its right eye). Throws RenderError naming a file that cannot be written.
    std::vector<std::filesystem::path> add(const std::filesystem::path& file, std::uint32_t eye, const ImageRgba8& image);

private:
    StereoOutput output_;
    ImageRgba8 left_;  // a composition's left eye until its right arrives
};

}  // namespace cave
