#pragma once
// The empty CAVE as the depth camera sees it, learned from frames taken before the trainee
// steps in; whatever is nearer than that background by more than the sensor's noise is
// foreground. Per pixel the model keeps the farthest reading seen (the Kinect's errors are
// mostly missing readings and the odd near outlier, rarely a far one), so a few frames
// suffice and a person passing through the learning frames does not stay behind.
#include <cstdint>
#include <span>
#include <vector>

namespace cave {

class BackgroundModel {
public:
    BackgroundModel() = default;
    BackgroundModel(std::uint32_t width, std::uint32_t height);

    // Adds one frame of the empty scene (width * height millimetres).
    void learn(std::span<const std::uint16_t> frame_mm);
    std::uint32_t frames_learned() const { return frames_; }
    bool empty() const { return frames_ == 0; }
    std::uint32_t width() const { return width_; }
    std::uint32_t height() const { return height_; }

    // The noise allowance at a background distance: a reading is foreground when it is
    // nearer than the background by more than this. Kinect v1 noise grows with distance.
    static std::uint16_t tolerance_mm(std::uint16_t background_mm);
    bool is_foreground(std::size_t pixel, std::uint16_t depth_mm) const {
        if (depth_mm == 0) return false;
        const std::uint16_t bg = far_mm_[pixel];
        return bg == 0 || depth_mm + tolerance_mm(bg) < bg;  // never seen: anything there is new
    }
    // mask[i] = 1 where frame[i] is foreground.
    void foreground(std::span<const std::uint16_t> frame_mm, std::span<std::uint8_t> mask) const;

private:
    std::uint32_t width_ = 0, height_ = 0, frames_ = 0;
    std::vector<std::uint16_t> far_mm_;
};

}  // namespace cave
