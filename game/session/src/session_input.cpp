#include "cave/session/session_input.hpp"

#include <algorithm>
#include <cmath>

#include "cave/core/hash.hpp"
#include "cave/core/log.hpp"
#include "cave/record/sample_codec.hpp"

namespace cave {

SessionInput::SessionInput(bool live, ActionMapConfig actions)
    : live_(live),
      hub_(live ? static_cast<const TimeSource&>(host_clock_) : session_clock_),
      actions_(std::move(actions)),
      digest_(StateHasher::offset_basis) {}

std::unique_ptr<SessionInput> SessionInput::replay(std::shared_ptr<const McapReader> recording, ActionMapConfig actions, ReplayOptions options,
                                                   const DeviceWrapper& wrap) {
    std::unique_ptr<SessionInput> in(new SessionInput(false, std::move(actions)));
    // A looped or seeked replay is not the recorded session: its steps are not checked.
    if (options.steps && options.skip == 0 && !options.loop) in->step_log_ = options.steps;
    for (auto& device : replay_devices(std::move(recording), options)) in->hub_.add(wrap ? wrap(std::move(device)) : std::move(device));
    in->start();
    return in;
}

std::unique_ptr<SessionInput> SessionInput::resume(std::shared_ptr<const McapReader> recording, std::vector<std::unique_ptr<Device>> devices,
                                                   ActionMapConfig actions) {
    const std::string file = recording->path().string();
    auto log = StepLog::read(*recording);
    if (!log)
        throw RecordError(file + ": no session/steps log (recorded by an older version, or not a live session): it cannot resume a live session");
    std::unique_ptr<SessionInput> in(new SessionInput(true, std::move(actions)));
    for (auto& device : devices) in->hub_.add(std::move(device));
    ReplayOptions options;
    options.steps = log;
    in->catch_up_ = std::make_unique<DeviceHub>(in->session_clock_);
    for (auto& device : replay_devices(recording, options)) in->catch_up_->add(std::move(device));
    // The replayed streams stand in for the live ones: the same, in the same order.
    const auto& live = in->hub_.streams();
    const auto& recorded = in->catch_up_->streams();
    std::string difference;
    for (std::size_t i = 0; i < std::max(live.size(), recorded.size()) && difference.empty(); ++i) {
        if (i >= live.size()) difference = "it has " + recorded[i].channel() + ", which no live device gives";
        else if (i >= recorded.size()) difference = "the live " + live[i].channel() + " is not in it";
        else if (live[i].channel() != recorded[i].channel() || live[i].info.kind != recorded[i].info.kind)
            difference = "stream " + std::to_string(i) + " is " + recorded[i].channel() + " there, " + live[i].channel() + " live";
    }
    if (!difference.empty())
        throw RecordError(file + ": its devices are not this session's (" + difference + "): resume with the --devices it was recorded with");
    in->step_log_ = log;
    in->resumed_until_ = log->covered_until();
    in->catch_up_->start();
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
    if (live_) recorder_->keep_step_log();  // the host clock's steps, for exact replays and resuming
}

void SessionInput::ring_to(const std::filesystem::path& base, Nanoseconds window, std::size_t max_bytes, const SessionMetadata& session,
                           McapWriterOptions options) {
    ring_ = std::make_unique<RingRecorder>(hub_.streams(), session, std::move(options), window, max_bytes);
    ring_base_ = base;
    // "Keep this": F9, or the console's keep (which is also what a replay of it presses).
    const auto& streams = hub_.streams();
    for (std::size_t i = 0; i < streams.size(); ++i) {
        const HubStream& s = streams[i];
        const auto& e = s.info.elements;
        const char* wanted = s.device == "keyboard" ? "F9" : s.device == "console.0" ? "keep" : nullptr;
        if (!wanted || (s.info.kind != SampleKind::buttons && s.info.kind != SampleKind::gpio_event)) continue;
        if (const auto it = std::find(e.begin(), e.end(), wanted); it != e.end())
            keep_triggers_.push_back({static_cast<std::uint16_t>(i), static_cast<std::uint32_t>(it - e.begin())});
    }
}

void SessionInput::watch_keep(const Sample& s) {
    for (KeepTrigger& t : keep_triggers_) {
        if (t.stream != s.stream) continue;
        bool down = t.down;
        if (s.kind == SampleKind::buttons && t.element < 32) down = ((s.data.buttons >> t.element) & 1u) != 0;
        else if (s.kind == SampleKind::gpio_event && s.data.gpio.line == t.element) down = s.data.gpio.rising != 0;
        if (down && !t.down) keep_requested_ = true;
        t.down = down;
    }
}

void SessionInput::keep_ring() {
    keep_requested_ = false;
    const auto file = ring_file(ring_base_, static_cast<unsigned>(kept_.size() + 1));
    try {
        std::error_code ec;
        if (file.has_parent_path()) std::filesystem::create_directories(file.parent_path(), ec);  // --out is made at the end
        const McapWriterStats st = ring_->keep(file);
        kept_.push_back(file);
        log_info("record", "kept the last {} s ({} messages) in {}{}", std::round(ns_to_seconds(ring_->span()) * 10.0) / 10.0, st.messages,
                 file.string(), ring_->dropped_for_bytes() ? " (the memory bound cut the window short)" : "");
    } catch (const RecordError& e) {
        log_warn("record", "could not keep the ring's samples: {}", e.what());  // the session goes on; the ring still holds them
    }
}

bool SessionInput::finish_recording() {
    if (!recorder_ || recording_closed_) return false;
    recorder_->close();
    recording_closed_ = true;
    return true;
}

std::optional<HeadPose> SessionInput::head() const {
    if (!actions_.head().tracked) return std::nullopt;
    return HeadPose{actions_.head().position, actions_.head().orientation};
}

void SessionInput::deliver(DeviceHub& hub) {
    last_sequence_.assign(hub.streams().size(), -1);
    hub.drain([&](const Sample& delivered) {
        Sample renumbered;
        const bool shift = !sequence_base_.empty() && delivered.stream < sequence_base_.size() && sequence_base_[delivered.stream] > 0;
        if (shift) {
            renumbered = delivered;
            renumbered.sequence += sequence_base_[delivered.stream];
        }
        const Sample& s = shift ? renumbered : delivered;
        ++samples_;
        encode_sample(s, hub.depth_pool(), scratch_);
        StateHasher h;
        h.value(digest_).value(s.stream).value(s.sequence).value(s.host_time).value(s.device_time);
        h.bytes(scratch_.data(), scratch_.size());
        digest_ = h.digest();
        if (recorder_) recorder_->record(s, scratch_);  // the bytes just encoded for the digest
        if (ring_) {
            ring_->record(s, hub.depth_pool());
            watch_keep(s);
        }
        if (s.stream < last_sequence_.size()) {
            last_sequence_[s.stream] = std::max<std::int64_t>(last_sequence_[s.stream], s.sequence);
            if (next_sequence_.size() <= s.stream) next_sequence_.resize(s.stream + 1u, 0);
            next_sequence_[s.stream] = std::max(next_sequence_[s.stream], s.sequence + 1);
        }
        actions_.feed(s);
    });
}

void SessionInput::check_step(const StepLog::Step* recorded, Nanoseconds step_end) {
    if (!recorded || recorded->digest == 0) return;  // 0: not known (a cut recording, cave mcap cut)
    ++step_check_.checked;
    if (recorded->digest == digest_) return;
    if (step_check_.mismatched++ == 0) {
        step_check_.first_mismatch = step_end;
        log_warn("input",
                 "the replay left the recorded session at {} s: the input digest after that step is not the one recorded "
                 "(a different engine version or action map?); it goes on, no longer exact",
                 ns_to_seconds(step_end));
    }
}

void SessionInput::step(Nanoseconds step_end, double dt) {
    const bool from_recording = catch_up_ && step_end <= *resumed_until_;
    if (catch_up_ && !from_recording) {
        // The recording's end: the live devices take over (what they sent meanwhile waits
        // in their queues and comes now).
        catch_up_->stop();
        catch_up_.reset();
        log_info("input", "resumed: the recording replayed up to {} s of session time, {} steps checked, {} differed; live devices from here",
                 ns_to_seconds(*resumed_until_), step_check_.checked, step_check_.mismatched);
        // The live streams go on numbering where the recording's ended (its step log and
        // the new recording need each stream's sequence to keep rising).
        sequence_base_ = next_sequence_;
    }
    if (from_recording) {
        session_clock_.set(step_end);
        catch_up_->poll(step_end);
        deliver(*catch_up_);
    } else if (live_) {
        hub_.poll(host_clock_.now());
        deliver(hub_);
    } else {
        session_clock_.set(step_end);
        hub_.poll(step_end);
        deliver(hub_);
    }
    actions_.update(dt);
    for (std::size_t b = 0; b < held_seconds_.size(); ++b)
        if (actions_.button(static_cast<int>(b))) held_seconds_[b] += dt;
    if (actions_.aim().from_device) aim_device_seconds_ += dt;
    digest_ = StateHasher{}.value(digest_).value(actions_.state_hash()).digest();
    // The recorded step this one repeats (a replay, or a resume's catch-up), if any.
    const StepLog::Step* recorded = step_log_ && (!live_ || from_recording) ? step_log_->step(step_end) : nullptr;
    check_step(recorded, step_end);
    if (recorder_) {
        if (recorder_->keeps_step_log()) {
            delivered_.clear();
            for (std::size_t i = 0; i < last_sequence_.size(); ++i)
                if (last_sequence_[i] >= 0) delivered_.emplace_back(static_cast<std::uint16_t>(i), static_cast<std::uint32_t>(last_sequence_[i]));
            // A replayed step keeps its recorded time (chunks stay in time order).
            recorder_->record_step(step_end, recorded ? recorded->host_time : host_clock_.now(), digest_, delivered_);
        }
        recorder_->flush_due(host_clock_.now());
    }
    if (ring_ && keep_requested_) keep_ring();
}

}  // namespace cave
