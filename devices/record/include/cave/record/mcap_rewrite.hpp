#pragma once
// A recording written again, as the `cave mcap` tools need it (docs/devices.md):
// `recover` writes what a damaged file still holds as a clean file (every chunk CRC'd, the
// summary and indexes rebuilt), `filter` keeps only some streams, `merge` makes two
// recordings of one session one. What is written is what
// the reader recovers -- the header's profile and library, the schemas and channels, every
// recovered message in file order with its sequence, log and publish times, the metadata
// records and the attachments -- so a replay of the result is the replay of the input (of
// the streams kept).
//
// Channel ids are given afresh in the input's order; a live session's step log (channel
// "session/steps", step_log.hpp), which names channels by id, is rewritten to the new ids
// and loses the channels not kept. The step log itself is always kept.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>

#include "cave/core/clock.hpp"
#include "cave/record/mcap.hpp"
#include "cave/record/mcap_reader.hpp"

namespace cave {

struct McapRewriteOptions {
    std::function<bool(const McapChannel&)> keep;  // which channels; empty: all
    Compression compression = Compression::zstd;
};

struct McapRewriteResult {
    std::uint64_t messages = 0;  // written
    std::uint64_t messages_dropped = 0;  // of channels not kept
    std::uint64_t channels = 0;  // written
    std::uint64_t step_records_rewritten = 0;
};

// Throws RecordError naming `out` when it cannot be written (and removes what it wrote),
// or naming `out` when it is the input.
McapRewriteResult rewrite_recording(const McapReader& in, const std::filesystem::path& out, const McapRewriteOptions& options = {});

// Two recordings of one session (a second camera's recorder beside the session's) as one:
// every message of both in log-time order (a tie: the first's first), each file's own order
// kept, the channels of `a` then those of `b`, both files' metadata records. One step log,
// `a`'s; `b`'s is left out (counted in messages_dropped). Both files' attachments. A stream both have is an error
// naming it (filter one of them first), as is `out` being an input.
McapRewriteResult merge_recordings(const McapReader& a, const McapReader& b, const std::filesystem::path& out,
                                   Compression compression = Compression::zstd);

// `cave mcap cut`: the interval [from, to) of a recording as a recording of its own, which
// replays from its start. Times are the recording's session time: a step-logged live
// recording's step ends, a session clock's times, else time since the first message.
//   - Every device stream's last message before `from` comes first (the state the devices
//     were in: a held button, the head's pose, the last depth frame, a GPIO line's level),
//     delivered in the cut's first step; relative streams (mouse motion) have none.
//   - A session clock's times, and a step log's step ends, count from `from`: the replay
//     of the cut is at its 0 where the recording was at `from`. Host times stay.
//   - The step log keeps the steps in the interval; their input digests are unknown (0:
//     the digest runs over the whole session), so a replay of the cut checks none.
//   - The metadata records and attachments are kept; a "cut" record says what was cut.
struct McapCutOptions {
    Nanoseconds from = 0;
    std::optional<Nanoseconds> to;  // none: to the end
    Compression compression = Compression::zstd;
};
struct McapCutResult {
    McapRewriteResult written;
    std::uint64_t state_messages = 0;  // the streams' last messages before `from`
    std::string clock;  // "steps", "session" or "first-message": what the times count
    Nanoseconds length = 0;  // the recording's, on that clock
};
// Throws RecordError naming the file and the option for a `from` at or past the end, a `to`
// not after `from`, or an unwritable `out`.
McapCutResult cut_recording(const McapReader& in, const std::filesystem::path& out, const McapCutOptions& options);

}  // namespace cave
