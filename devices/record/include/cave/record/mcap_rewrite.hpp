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

}  // namespace cave
