#include "cave/depth/skeleton_filter.hpp"

#include <algorithm>

namespace cave {

SkeletonFilter::SkeletonFilter(SkeletonFilterParams params) : p_(params) { reset(); }

void SkeletonFilter::reset() {
    for (Joint& j : joints_) {
        for (OneEuroFilter& f : j.axis) f = OneEuroFilter(p_.filter);
        j.held = {};
        j.seen_at = -1.0;
        j.seen_confidence = 0.0f;
    }
    body_seen_at_ = -1.0;
}

std::optional<Skeleton> SkeletonFilter::update(const std::optional<Skeleton>& seen, double t, const DepthIntrinsics& intrinsics) {
    if (seen) body_seen_at_ = t;
    if (body_seen_at_ < 0.0 || t - body_seen_at_ > p_.hold_s) {
        reset();
        return std::nullopt;
    }
    // How much of a joint's confidence is left `age` seconds after it was last seen.
    const auto fading = [&](double age) { return static_cast<float>(std::clamp(1.0 - age / p_.hold_s, 0.0, 1.0)); };
    Skeleton out;
    for (std::size_t i = 0; i < skeleton_joint_count; ++i) {
        Joint& j = joints_[i];
        const JointEstimate* now = seen ? &seen->joints[i] : nullptr;
        if (now && now->confidence >= p_.min_confidence) {
            vec3 p;
            for (int a = 0; a < 3; ++a)
                p[a] = static_cast<float>(j.axis[static_cast<std::size_t>(a)].filter(static_cast<double>(now->position[a]), t));
            j.held = {intrinsics.project(p), p, now->confidence};
            j.seen_at = t;
            j.seen_confidence = now->confidence;
            out.joints[i] = j.held;
        } else if (j.seen_at >= 0.0 && t - j.seen_at <= p_.hold_s) {
            out.joints[i] = j.held;  // held where it was last seen, fading
            out.joints[i].confidence = j.seen_confidence * fading(t - j.seen_at);
        } else {
            // Not seen for longer than the hold: the frame's own guess (or nothing), afresh.
            for (OneEuroFilter& f : j.axis) f.reset();
            j.seen_at = -1.0;
            if (now) out.joints[i] = *now;
            out.joints[i].confidence = now ? now->confidence : 0.0f;
        }
    }
    if (!seen) {
        // The whole body unseen: every joint fades together from when the body was last seen.
        for (std::size_t i = 0; i < skeleton_joint_count; ++i)
            out.joints[i].confidence = std::min(out.joints[i].confidence, joints_[i].seen_confidence * fading(t - body_seen_at_));
    }
    return out;
}

}  // namespace cave
