#include "session_input.hpp"

#include "cave/core/hash.hpp"
#include "cave/record/replay.hpp"
#include "cave/record/sample_codec.hpp"

namespace cave {

SessionInput::SessionInput(std::shared_ptr<const McapReader> recording, ActionMapConfig actions, ReplayOptions options)
    : recording_(std::move(recording)), hub_(clock_), actions_(std::move(actions)), digest_(StateHasher::offset_basis) {
    for (auto& device : replay_devices(recording_, options)) hub_.add(std::move(device));
    actions_.bind(hub_.streams());
    held_seconds_.assign(actions_.config().buttons.size(), 0.0);
    hub_.start();
}

std::optional<HeadPose> SessionInput::head() const {
    if (!actions_.head().tracked) return std::nullopt;
    return HeadPose{actions_.head().position, actions_.head().orientation};
}

void SessionInput::step(Nanoseconds step_end, double dt) {
    clock_.set(step_end);
    hub_.poll(step_end);
    hub_.drain([&](const Sample& s) {
        ++samples_;
        encode_sample(s, hub_.depth_pool(), scratch_);
        StateHasher h;
        h.value(digest_).value(s.stream).value(s.sequence).value(s.host_time).value(s.device_time);
        h.bytes(scratch_.data(), scratch_.size());
        digest_ = h.digest();
        actions_.feed(s);
    });
    actions_.update(dt);
    for (std::size_t b = 0; b < held_seconds_.size(); ++b)
        if (actions_.button(static_cast<int>(b))) held_seconds_[b] += dt;
    digest_ = StateHasher{}.value(digest_).value(actions_.state_hash()).digest();
}

}  // namespace cave
