#pragma once
// Replay: a recording presented as the devices it came from. Each recorded device becomes
// a ReplayDevice with the same id and streams, polled on the simulation thread; at each
// poll it emits the samples whose recorded time (relative to the recording's first
// sample) has come, relative to when the replay connected. Driven by the simulation clock
// that is lock-step and deterministic (tests), by a steady clock real time. Raw-byte
// streams (HID reports) come out as raw bytes, so the same driver parser decodes them.
#include <memory>
#include <string>
#include <vector>

#include "cave/hal/device.hpp"
#include "cave/record/mcap_reader.hpp"
#include "cave/record/session_recorder.hpp"
#include "cave/record/step_log.hpp"

namespace cave {

struct RecordedStream {
    std::uint16_t channel = 0;
    std::string device;
    StreamInfo info;
};

// The streams a cave recording holds (channels with our metadata), in channel order.
std::vector<RecordedStream> recorded_streams(const McapReader& reader);
std::vector<std::string> recorded_devices(const McapReader& reader);  // in first-channel order
SessionMetadata recorded_session(const McapReader& reader);  // the "session" metadata record
std::uint64_t recording_start(const McapReader& reader);  // first log time
std::uint64_t recording_end(const McapReader& reader);  // last log time

enum class ReplayPacing {
    clock,  // samples come out when the hub's clock reaches their recorded time: lock-step
    // with a simulation clock, real time with a steady one
    manual,  // each poll delivers the next sample of this device, whatever the time (stepping)
};

struct ReplayOptions {
    ReplayPacing pacing = ReplayPacing::clock;
    bool loop = false;  // start again at the end (0.1 s after the last sample)
    std::uint64_t skip = 0;  // ns of the recording to skip at the start (seek)
    // The recording's times are its session's own clock, from 0 at the session's start (a
    // session on a manual clock: simulated devices, `cave run --bot --record`): each sample
    // comes at its recorded time on the replaying hub's clock, so a replay repeats the
    // recorded session step for step. Otherwise times count from the first sample, from
    // when the replay connected (live recordings, whose clock is the host's).
    bool session_time = false;
    // A live session's step log (step_log.hpp): each sample comes in the fixed step that
    // delivered it in the recorded session, with its recorded host time -- the session
    // repeated bit for bit. Times count in session time, as with session_time; `skip` drops
    // the steps up to it. Samples past the log's end (a truncated recording) never come.
    std::shared_ptr<const StepLog> steps;
};

class ReplayDevice final : public Device {
public:
    ReplayDevice(std::shared_ptr<const McapReader> reader, std::string device, ReplayOptions options = {});

    std::string id() const override { return device_; }
    std::vector<StreamInfo> streams() const override;
    bool connect(std::string& error) override;
    ReadResult read(SampleSink& sink, Nanoseconds now, Nanoseconds timeout) override;
    void disconnect() override {}
    bool threaded() const override { return false; }

    std::uint64_t undecodable() const { return undecodable_; }

private:
    void connect_cursor();  // to the start (with skip, unless a step log places samples)

    std::shared_ptr<const McapReader> reader_;
    std::string device_;
    ReplayOptions options_;
    std::vector<RecordedStream> streams_;
    std::vector<int> local_of_channel_;  // channel id -> local stream, -1 other devices
    McapCursor cursor_;
    McapMessage pending_{};
    bool has_pending_ = false;
    bool past_log_ = false;  // the step log ended before the recording (a truncated file)
    Nanoseconds origin_ = -1;  // session time of the recording's start (+ skip)
    std::uint64_t lap_ = 0;
    std::uint64_t start_ = 0, end_ = 0;
    std::uint64_t undecodable_ = 0;
};

// Every device of a recording as a ReplayDevice, for a hub.
std::vector<std::unique_ptr<Device>> replay_devices(std::shared_ptr<const McapReader> reader, ReplayOptions options = {});

}  // namespace cave
