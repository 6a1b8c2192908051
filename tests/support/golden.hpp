#pragma once
// Comparing a rendered image with a golden PNG reviewed into the source tree.
//
// Tolerance: every channel within 2/255 on at least 99.5% of pixels (rasteriser and
// driver versions differ in the last bit of edges and shading). On failure the actual
// image and an amplified difference are written to build/test-output/golden/.
// CAVE_UPDATE_GOLDENS=1 writes the image as the new golden instead (tools/update-goldens;
// look at every changed PNG before committing -- CI never does it).
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <string>

#include "cave/render/image.hpp"

namespace cave::test {

inline void expect_golden(const ImageRgba8& image, const std::filesystem::path& golden) {
    const std::string name = golden.stem().string();
    if (const char* update = std::getenv("CAVE_UPDATE_GOLDENS"); update && std::string(update) == "1") {
        std::filesystem::create_directories(golden.parent_path());
        write_png(golden, image);
        std::cout << "updated " << golden << "\n";
        return;
    }
    const auto out = std::filesystem::path(CAVE_TEST_OUTPUT_DIR) / "golden";
    if (!std::filesystem::exists(golden)) {
        write_png(out / (name + ".actual.png"), image);
        FAIL() << "no golden image " << golden << "; look at " << (out / (name + ".actual.png")) << " and run tools/update-goldens";
    }
    const ImageRgba8 expected = read_png(golden);
    const ImageDifference d = compare_images(image, expected, 2);
    if (!d.same_size || d.fraction_within < 0.995) {
        write_png(out / (name + ".actual.png"), image);
        if (d.same_size) write_png(out / (name + ".diff.png"), d.visual);
        ADD_FAILURE() << name << ": " << (d.same_size ? "" : "size differs; ") << d.fraction_within * 100
                      << "% of pixels within 2/255 (need 99.5%), max difference " << d.max_channel_difference << "; see " << out;
    }
}

}  // namespace cave::test
