#pragma once
// A tracked skeleton over time (issue 31): each joint's position through the 1€ filter
// (one_euro.hpp, per coordinate: steady when still, little lag when moving), and a
// confidence that lasts: a joint not seen in a frame (confidence under `min_confidence`)
// keeps its last smoothed position while its confidence falls to 0 over `hold_s`; after
// that it takes the frame's own guess again. A body not seen at all is held the same way,
// then gone. Frames come at any rate: the filter takes their timestamps.
#include <array>
#include <optional>

#include "cave/core/one_euro.hpp"
#include "cave/depth/skeleton_tracker.hpp"

namespace cave {

struct SkeletonFilterParams {
    OneEuroParams filter{30.0, 1.0, 8.0, 1.0};  // a joint moves faster than a head: less lag
    float min_confidence = 0.3f;  // below: the joint was not seen in that frame
    double hold_s = 0.5;
};

class SkeletonFilter {
public:
    explicit SkeletonFilter(SkeletonFilterParams params = {});
    // The frame at `t` (s): its skeleton, or none when no body was found. Returns the
    // smoothed skeleton (pixels projected with `intrinsics`), none once nothing has been
    // seen for hold_s.
    std::optional<Skeleton> update(const std::optional<Skeleton>& seen, double t, const DepthIntrinsics& intrinsics);
    void reset();

private:
    struct Joint {
        std::array<OneEuroFilter, 3> axis;
        JointEstimate held;
        double seen_at = -1.0;  // last time it was seen; < 0 never
        float seen_confidence = 0.0f;
    };
    SkeletonFilterParams p_;
    std::array<Joint, skeleton_joint_count> joints_;
    double body_seen_at_ = -1.0;
};

}  // namespace cave
