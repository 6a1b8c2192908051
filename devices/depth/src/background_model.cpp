#include "cave/depth/background_model.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace cave {

BackgroundModel::BackgroundModel(std::uint32_t width, std::uint32_t height)
    : width_(width), height_(height), far_mm_(static_cast<std::size_t>(width) * height, 0) {}

void BackgroundModel::learn(std::span<const std::uint16_t> frame_mm) {
    if (frame_mm.size() != far_mm_.size())
        throw std::invalid_argument("background model: a frame of " + std::to_string(frame_mm.size()) + " pixels, the model has " +
                                    std::to_string(far_mm_.size()));
    for (std::size_t i = 0; i < far_mm_.size(); ++i) far_mm_[i] = std::max(far_mm_[i], frame_mm[i]);
    ++frames_;
}

std::uint16_t BackgroundModel::tolerance_mm(std::uint16_t background_mm) {
    // 60 mm near, 3 % beyond 2 m: a few disparity steps of a Kinect v1 at that distance.
    return static_cast<std::uint16_t>(std::max(60, background_mm * 3 / 100));
}

void BackgroundModel::foreground(std::span<const std::uint16_t> frame_mm, std::span<std::uint8_t> mask) const {
    if (frame_mm.size() != far_mm_.size() || mask.size() != far_mm_.size())
        throw std::invalid_argument("background model: frame, mask and model sizes differ");
    for (std::size_t i = 0; i < far_mm_.size(); ++i) mask[i] = is_foreground(i, frame_mm[i]) ? 1 : 0;
}

}  // namespace cave
