#pragma once
// The fixed steps of a live session, as its recording keeps them (channel "session/steps").
//
// A live session's devices run on the host clock: which fixed step delivers a sample
// depends on when that step happened to run, so a replay by the samples' times alone puts
// some of them a step early or late, and the replayed session drifts from the one the
// trainee had. The recorder therefore writes one message after every step of a live
// session: the step's end in session time, the input digest after the step, and, for each
// stream that delivered samples in it, the sequence number of the last one. A replay that
// follows this log delivers every sample in the step it came in -- the same session, bit
// for bit -- and checks the digest step by step. It is also how a restarted render
// cluster resumes a live session (docs/cluster.md): the log says exactly how far the
// recording goes (a crash leaves a file truncated at its last flushed chunk).
//
// A digest of 0 is not known: a cut recording's steps (cave mcap cut) come without the
// history the digest runs over, and are not checked.
//
// Payload (little-endian): i64 step end (ns of session time), u64 digest, u16 n, then n
// times (u16 channel id, u32 last sequence). The message's log time is the host time of
// the step (so chunks stay in time order), its publish time the step end.
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "cave/core/clock.hpp"
#include "cave/record/mcap_reader.hpp"

namespace cave {

inline constexpr const char* step_log_topic = "session/steps";
inline constexpr const char* step_log_schema = "cave.session_step";
inline constexpr const char* step_log_encoding = "cave-steps-v1";

struct StepRecord {
    Nanoseconds step_end = 0;
    std::uint64_t digest = 0;
    std::vector<std::pair<std::uint16_t, std::uint32_t>> delivered;  // (channel id, last sequence)
};

void encode_step_record(const StepRecord& step, std::vector<std::uint8_t>& out);
bool decode_step_record(std::span<const std::uint8_t> payload, StepRecord& out, std::string& error);
std::string step_record_schema_text();

class StepLog {
public:
    // The log of a recording; null when it has none (recorded before logs existed, or not
    // live: a replay or a simulated session is lock-step by its clock already). Undecodable
    // messages are counted and end the log there (what follows cannot be placed).
    static std::shared_ptr<const StepLog> read(const McapReader& reader);

    std::size_t steps() const { return steps_.size(); }
    // The end of the last step recorded: the recording holds every sample of every step up to it.
    Nanoseconds covered_until() const { return steps_.empty() ? 0 : steps_.back().end; }
    // The step that delivered the message (channel, sequence): its end; none when that step
    // is past the end of the log (the tail of a truncated recording).
    std::optional<Nanoseconds> delivered_at(std::uint16_t channel, std::uint32_t sequence) const;
    struct Step {
        Nanoseconds end = 0;  // session time
        std::uint64_t digest = 0;  // the input digest after it
        Nanoseconds host_time = 0;  // when it ran (the message's log time)
    };
    // The recorded step that ended at `step_end`; null: no such step recorded.
    const Step* step(Nanoseconds step_end) const;
    std::uint64_t undecodable() const { return undecodable_; }
    const std::string& first_error() const { return first_error_; }

private:
    std::vector<std::vector<std::pair<std::uint32_t, Nanoseconds>>> by_channel_;  // channel id -> (last sequence, step end)
    std::vector<Step> steps_;  // in step order
    std::uint64_t undecodable_ = 0;
    std::string first_error_;
};

}  // namespace cave
