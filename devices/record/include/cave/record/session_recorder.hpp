#pragma once
// Records a session: one MCAP channel per device stream ("<device>/<stream>", with the
// device, stream, kind, rate and unit in the channel metadata and a schema per kind), the
// session's metadata as a "session" metadata record, every sample as a message (log_time
// the host receipt time, publish_time the device time or, without one, the host time).
#include <filesystem>
#include <map>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "cave/hal/device_hub.hpp"
#include "cave/record/mcap_writer.hpp"
#include "cave/record/step_log.hpp"

namespace cave {

struct SessionMetadata {
    std::string scenario = "none";
    std::uint64_t seed = 0;
    std::string trainee;  // a pseudonym ("trainee-17"), never a real name: see validate_pseudonym
    std::string engine_version;
    std::map<std::string, std::string> config_hashes;  // e.g. "display" -> "0x1234..."
    std::map<std::string, std::string> extra;

    std::map<std::string, std::string> to_map() const;
    static SessionMetadata from_map(const std::map<std::string, std::string>& m);
};

// Pseudonyms are lower-case letters, digits, '-' and '_', 1 to 32 of them: a real name
// ("Anna Schmidt") has capitals or spaces and is refused. Throws RecordError.
void validate_pseudonym(const std::string& pseudonym);

class SessionRecorder {
public:
    SessionRecorder(const std::filesystem::path& path, const std::vector<HubStream>& streams, const SessionMetadata& session,
                    McapWriterOptions options = {});

    void record(const Sample& s, const DepthFramePool& pool);
    // The same with the payload already encoded (encode_sample), for callers that need it too.
    void record(const Sample& s, std::span<const std::uint8_t> payload);
    // A live session's step log (step_log.hpp): call once, before the first sample.
    void keep_step_log();
    bool keeps_step_log() const { return step_channel_ >= 0; }
    // After each step: its end (session time), the host time it ran at, the input digest
    // after it, and (hub stream, last sequence) of each stream that delivered samples in it.
    void record_step(Nanoseconds step_end, Nanoseconds host_time, std::uint64_t digest,
                     std::span<const std::pair<std::uint16_t, std::uint32_t>> delivered);
    // A file that made the session, kept in the recording (an MCAP attachment at the
    // session's start): the scenario, the scene, the display, the input map, the devices'
    // configs. `name` is its path in a content folder ("scenarios/kitchen.json").
    void attach(const std::string& name, const std::string& media_type, std::span<const std::uint8_t> data) {
        writer_.add_attachment(name, media_type, data, 0);
    }
    // A file the session made (its report), at the time of the last message recorded.
    void attach_at_end(const std::string& name, const std::string& media_type, std::span<const std::uint8_t> data) {
        writer_.add_attachment(name, media_type, data, static_cast<Nanoseconds>(writer_.last_log_time()));
    }
    void flush_due(Nanoseconds wall_now) { writer_.flush_due(wall_now); }
    void close() { writer_.close(); }
    const McapWriterStats& stats() const { return writer_.stats(); }
    const std::filesystem::path& path() const { return writer_.path(); }

private:
    McapWriter writer_;
    std::vector<std::uint16_t> channel_of_stream_;
    std::vector<std::uint8_t> scratch_;
    int step_channel_ = -1;
    std::uint32_t steps_ = 0;
    StepRecord step_;
};

}  // namespace cave
