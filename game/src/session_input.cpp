#include "session_input.hpp"

#include "cave/core/hash.hpp"
#include "cave/record/replay.hpp"
#include "cave/record/sample_codec.hpp"

namespace cave {

namespace {
constexpr float min_head_confidence = 0.5f;  // below: keep the last good pose (the paper's dark-scene dropouts)
}

SessionInput::SessionInput(std::shared_ptr<const McapReader> recording)
    : recording_(std::move(recording)), hub_(clock_), digest_(StateHasher::offset_basis) {
    for (auto& device : replay_devices(recording_)) hub_.add(std::move(device));
    hub_.start();
}

void SessionInput::step(Nanoseconds step_end) {
    clock_.set(step_end);
    hub_.poll(step_end);
    hub_.drain([&](const Sample& s) {
        ++samples_;
        encode_sample(s, hub_.depth_pool(), scratch_);
        StateHasher h;
        h.value(digest_).value(s.stream).value(s.sequence).value(s.host_time).value(s.device_time);
        h.bytes(scratch_.data(), scratch_.size());
        digest_ = h.digest();
        if (s.kind == SampleKind::pose && s.data.pose.confidence >= min_head_confidence) {
            HeadPose pose;
            pose.position = vec3(s.data.pose.position[0], s.data.pose.position[1], s.data.pose.position[2]);
            pose.orientation = glm::normalize(quat(s.data.pose.orientation[3], s.data.pose.orientation[0], s.data.pose.orientation[1],
                                                   s.data.pose.orientation[2]));
            head_ = pose;
        }
    });
}

}  // namespace cave
