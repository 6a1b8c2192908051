#pragma once
// The devices feeding a session, and optionally its recording.
// - Replayed: a recording's devices on a hub whose clock is the simulation's. Every fixed
//   step polls them up to the step's end and applies what arrived (lock-step: the same
//   recording gives the same steps, whatever the machine or thread count).
// - Live: devices on the host clock (a window's keyboard and mouse, gamepads), polled at
//   every step.
// - Resumed: a live session restarted part-way (a render cluster's rank died): its own
//   recording replayed step for step up to where its step log ends, then the live devices.
// Samples feed the action map; the tracked head drives the display rig; every sample goes
// into a digest that joins the session's state hash, and into the recording if one is kept.
// A live session's recording keeps a step log (cave/record/step_log.hpp) that says which
// step delivered each sample and the digest after it: replays of it are exact, and checked.
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include "cave/display/rig.hpp"
#include "cave/hal/device_hub.hpp"
#include "cave/input/action_map.hpp"
#include "cave/record/mcap_reader.hpp"
#include "cave/record/replay.hpp"
#include "cave/record/ring_recorder.hpp"
#include "cave/record/session_recorder.hpp"

namespace cave {

class SessionInput {
public:
    using DeviceWrapper = std::function<std::unique_ptr<Device>(std::unique_ptr<Device>)>;
    static std::unique_ptr<SessionInput> replay(std::shared_ptr<const McapReader> recording, ActionMapConfig actions, ReplayOptions options = {},
                                                const DeviceWrapper& wrap = {});
    static std::unique_ptr<SessionInput> live(std::vector<std::unique_ptr<Device>> devices, ActionMapConfig actions);
    // Simulated devices on the session clock, polled in lock-step as a replay is.
    static std::unique_ptr<SessionInput> simulated(std::vector<std::unique_ptr<Device>> devices, ActionMapConfig actions);
    // A live session resumed from its own recording (which must have a step log and the
    // same streams as `devices`; throws RecordError naming the file otherwise).
    static std::unique_ptr<SessionInput> resume(std::shared_ptr<const McapReader> recording, std::vector<std::unique_ptr<Device>> devices,
                                                ActionMapConfig actions);

    // Steps replayed from a step log whose recorded digest was compared with this session's.
    struct StepCheck {
        std::uint64_t checked = 0, mismatched = 0;
        Nanoseconds first_mismatch = -1;  // the end of the first step that differed
    };
    const StepCheck& step_check() const { return step_check_; }
    // A resumed session: the session time up to which the recording was replayed (its step
    // log's end); none otherwise. catching_up(): the recording is still being replayed.
    std::optional<Nanoseconds> resumed_until() const { return resumed_until_; }
    bool catching_up() const { return catch_up_ != nullptr; }

    // Keeps every sample in an MCAP file (call before the first step). Throws RecordError.
    void record_to(const std::filesystem::path& file, const SessionMetadata& session, McapWriterOptions options = {});
    bool finish_recording();  // true when this call closed the recording
    // Ring-buffer capture instead (cave run --record-ring): the last `window` of samples in
    // memory (at most `max_bytes`), written to ring_file(base, 1), (base, 2), ... each time
    // the instructor asks to keep them -- keyboard F9, the console's "keep" (console.0's
    // line), or request_keep() (SIGUSR1) -- at the end of that step. Call before the first
    // step. The files have no step log: a live one replays by its samples' times.
    void ring_to(const std::filesystem::path& base, Nanoseconds window, std::size_t max_bytes, const SessionMetadata& session,
                 McapWriterOptions options = {});
    void request_keep() { keep_requested_ = true; }
    const std::vector<std::filesystem::path>& kept() const { return kept_; }
    // A file that made the session, into the recording (nothing when not recording).
    void attach_to_recording(const std::string& name, const std::string& media_type, std::span<const std::uint8_t> data) {
        if (recorder_) recorder_->attach(name, media_type, data);
        if (ring_) ring_->attach(name, media_type, data);
    }
    void attach_at_end_of_recording(const std::string& name, const std::string& media_type, std::span<const std::uint8_t> data) {
        if (recorder_) recorder_->attach_at_end(name, media_type, data);
    }

    // Delivers the samples due up to `step_end` (session time from the start; live devices
    // deliver what has arrived) to the action map and updates it for a step of `dt` seconds.
    void step(Nanoseconds step_end, double dt);

    // The tracked head pose; none until the tracker has streamed a confident one.
    std::optional<HeadPose> head() const;
    const ActionMap& actions() const { return actions_; }
    // Seconds each button action was held, in configuration order.
    const std::vector<double>& held_seconds() const { return held_seconds_; }
    // How long the extinguisher's aim came from a device (the Wii remote) rather than the view.
    double aim_device_seconds() const { return aim_device_seconds_; }
    std::uint64_t digest() const { return digest_; }
    std::uint64_t samples() const { return samples_; }
    bool finished() const { return hub_.all_finished(); }
    const DeviceHub& hub() const { return hub_; }
    const SessionRecorder* recorder() const { return recorder_.get(); }

private:
    SessionInput(bool live, ActionMapConfig actions);
    void start();
    void deliver(DeviceHub& hub);
    void check_step(const StepLog::Step* recorded, Nanoseconds step_end);
    void watch_keep(const Sample& s);  // the instructor's "keep this" in a sample
    void keep_ring();

    bool live_;
    ManualTimeSource session_clock_;
    SteadyTimeSource host_clock_;
    DeviceHub hub_;
    ActionMap actions_;
    std::unique_ptr<SessionRecorder> recorder_;
    bool recording_closed_ = false;
    std::unique_ptr<RingRecorder> ring_;
    std::filesystem::path ring_base_;
    struct KeepTrigger {
        std::uint16_t stream;
        std::uint32_t element;  // a buttons stream's bit, a GPIO stream's line
        bool down = false;
    };
    std::vector<KeepTrigger> keep_triggers_;
    bool keep_requested_ = false;
    std::vector<std::filesystem::path> kept_;
    std::shared_ptr<const StepLog> step_log_;  // the replayed recording's: checked step by step
    std::unique_ptr<DeviceHub> catch_up_;  // a resumed session's own recording, until its log ends
    std::optional<Nanoseconds> resumed_until_;
    StepCheck step_check_;
    std::vector<std::int64_t> last_sequence_;  // per stream, in this step (-1: none)
    std::vector<std::pair<std::uint16_t, std::uint32_t>> delivered_;
    std::vector<std::uint32_t> next_sequence_;  // per stream: one past the last sequence delivered
    std::vector<std::uint32_t> sequence_base_;  // per stream: added to live sequences after a resume
    std::vector<std::uint8_t> scratch_;
    std::vector<double> held_seconds_;
    double aim_device_seconds_ = 0;
    std::uint64_t digest_;
    std::uint64_t samples_ = 0;
};

}  // namespace cave
