#include "session_input.hpp"

#include "cave/core/hash.hpp"
#include "cave/record/sample_codec.hpp"

namespace cave {

SessionInput::SessionInput(bool live, ActionMapConfig actions)
    : live_(live),
      hub_(live ? static_cast<const TimeSource&>(host_clock_) : session_clock_),
      actions_(std::move(actions)),
      digest_(StateHasher::offset_basis) {}

std::unique_ptr<SessionInput> SessionInput::replay(std::shared_ptr<const McapReader> recording, ActionMapConfig actions,
                                                   ReplayOptions options, const DeviceWrapper& wrap) {
    std::unique_ptr<SessionInput> in(new SessionInput(false, std::move(actions)));
    for (auto& device : replay_devices(std::move(recording), options)) in->hub_.add(wrap ? wrap(std::move(device)) : std::move(device));
    in->start();
    return in;
}

std::unique_ptr<SessionInput> SessionInput::live(std::vector<std::unique_ptr<Device>> devices, ActionMapConfig actions) {
    std::unique_ptr<SessionInput> in(new SessionInput(true, std::move(actions)));
    for (auto& device : devices) in->hub_.add(std::move(device));
    in->start();
    return in;
}

std::unique_ptr<SessionInput> SessionInput::simulated(std::vector<std::unique_ptr<Device>> devices, ActionMapConfig actions) {
    std::unique_ptr<SessionInput> in(new SessionInput(false, std::move(actions)));
    for (auto& device : devices) in->hub_.add(std::move(device));
    in->start();
    return in;
}

void SessionInput::start() {
    actions_.bind(hub_.streams());
    held_seconds_.assign(actions_.config().buttons.size(), 0.0);
    hub_.start();
}

void SessionInput::record_to(const std::filesystem::path& file, const SessionMetadata& session, McapWriterOptions options) {
    recorder_ = std::make_unique<SessionRecorder>(file, hub_.streams(), session, std::move(options));
}

void SessionInput::finish_recording() {
    if (recorder_) recorder_->close();
}

std::optional<HeadPose> SessionInput::head() const {
    if (!actions_.head().tracked) return std::nullopt;
    return HeadPose{actions_.head().position, actions_.head().orientation};
}

void SessionInput::step(Nanoseconds step_end, double dt) {
    if (live_) {
        hub_.poll(host_clock_.now());
    } else {
        session_clock_.set(step_end);
        hub_.poll(step_end);
    }
    hub_.drain([&](const Sample& s) {
        ++samples_;
        encode_sample(s, hub_.depth_pool(), scratch_);
        StateHasher h;
        h.value(digest_).value(s.stream).value(s.sequence).value(s.host_time).value(s.device_time);
        h.bytes(scratch_.data(), scratch_.size());
        digest_ = h.digest();
        if (recorder_) recorder_->record(s, scratch_);  // the bytes just encoded for the digest
        actions_.feed(s);
    });
    if (recorder_) recorder_->flush_due(host_clock_.now());
    actions_.update(dt);
    for (std::size_t b = 0; b < held_seconds_.size(); ++b)
        if (actions_.button(static_cast<int>(b))) held_seconds_[b] += dt;
    if (actions_.aim().from_device) aim_device_seconds_ += dt;
    digest_ = StateHasher{}.value(digest_).value(actions_.state_hash()).digest();
}

}  // namespace cave
