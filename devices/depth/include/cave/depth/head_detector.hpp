#pragma once
// Heads in one depth image, found by their shape: a head-sized round region with nothing
// above it, free on at least one side, a neck below and shoulders on BOTH sides a little
// lower. The last test is what keeps a raised hand from becoming the head -- a fist at the
// end of a forearm has no shoulders -- and why the topmost pixel is never taken on trust.
//
// The test points are placed in metres around a 3-D head centre and projected into the
// image with the intrinsics, offset along gravity as the camera sees it (`down_in_camera`,
// from the camera's pose): the same template works for a camera in front at chest height
// and for the paper's camera 2.80 m up behind the trainee, where the shoulders appear
// closer under the head. A test point is "body" when its reading lies within a depth
// window around the point's own depth, "free" otherwise (no reading, background, or
// something far behind).
//
// Candidates are the top edges of foreground regions on a grid of `step` pixels; of those
// passing every gate, the topmost within 0.4 m (or `separation_m` if larger) of each other
// is the head -- a shoulder beside a head can pass the template too -- and is refined to the
// head's middle (its outline and median depth). Allocation-free once warm.
#include <cstdint>
#include <span>
#include <vector>

#include "cave/core/math.hpp"
#include "cave/depth/depth_image.hpp"

namespace cave {

struct HeadDetectorParams {
    std::uint32_t step = 2;  // candidate grid, pixels
    float min_depth_m = 0.4f, max_depth_m = 8.0f;
    float head_radius_m = 0.095f;  // the head as a sphere: its centre lies behind the visible surface
    float min_confidence = 0.55f;
    float separation_m = 0.25f;  // two detections closer than this are one head
    vec3 down_in_camera{0.0f, 1.0f, 0.0f};  // gravity in camera coordinates; image-down for a level camera
};

struct HeadDetection {
    vec2 pixel;  // the head centre's image position, from the top-left
    vec3 position;  // the head centre, camera frame (x right, y down, z forward), m
    float confidence;  // 0..1: how well the head-and-shoulders template fits
};

class HeadDetector {
public:
    explicit HeadDetector(HeadDetectorParams params = {}) : p_(params) {}
    const HeadDetectorParams& params() const { return p_; }
    void set_down_in_camera(vec3 down) { p_.down_in_camera = glm::normalize(down); }

    // Heads in `image`, best first. `foreground` (optional, width * height) masks out the
    // background; empty means every reading counts (frames with the background removed).
    void detect(const DepthImage& image, std::span<const std::uint8_t> foreground, std::vector<HeadDetection>& heads);
    std::vector<HeadDetection> detect(const DepthImage& image, std::span<const std::uint8_t> foreground = {}) {
        std::vector<HeadDetection> heads;
        detect(image, foreground, heads);
        return heads;
    }

private:
    struct Candidate {
        vec3 centre;  // camera frame
        float score;
    };
    HeadDetectorParams p_;
    std::vector<Candidate> candidates_;
    std::vector<float> scratch_;
};

}  // namespace cave
