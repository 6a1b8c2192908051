#pragma once
// 8-bit RGBA images in memory, PNG files (stb), and image comparison for golden tests.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "cave/core/image_rgba8.hpp"

namespace cave {

// Throw RenderError naming the file on failure.
void write_png(const std::filesystem::path& path, const ImageRgba8& image);
// The PNG file's bytes write_png would write, in memory.
std::string encode_png(const ImageRgba8& image);
ImageRgba8 read_png(const std::filesystem::path& path);

// The rectangle at (x, y) of size w x h (clipped to the image): one screen of a rig's output.
ImageRgba8 crop_image(const ImageRgba8& image, std::uint32_t x, std::uint32_t y, std::uint32_t w, std::uint32_t h);

// Stereo compositions of a left and a right image of the same size.
// Anaglyph (red-cyan): red from the left eye, green and blue from the right.
ImageRgba8 compose_anaglyph(const ImageRgba8& left, const ImageRgba8& right);
// Even columns from the left eye, odd columns from the right.
ImageRgba8 compose_column_interleaved(const ImageRgba8& left, const ImageRgba8& right);

struct ImageDifference {
    bool same_size = false;
    double fraction_within = 0;  // of pixels whose every channel differs by <= tolerance
    int max_channel_difference = 0;
    ImageRgba8 visual;  // |a - b| amplified, for a person to look at
};

ImageDifference compare_images(const ImageRgba8& a, const ImageRgba8& b, int tolerance);

}  // namespace cave
