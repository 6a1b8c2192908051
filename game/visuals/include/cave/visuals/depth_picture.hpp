#pragma once
// Depth frames as pictures a person can check: near bright, far dark, no reading black,
// and the heads found drawn as rings (the best in green, others in yellow).
#include <span>

#include "cave/depth/depth_image.hpp"
#include "cave/depth/head_detector.hpp"
#include "cave/render/image.hpp"

namespace cave {

ImageRgba8 depth_picture(const DepthImage& frame, std::span<const HeadDetection> heads);

}  // namespace cave
