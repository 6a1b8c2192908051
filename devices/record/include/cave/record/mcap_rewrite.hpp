#pragma once
// A recording written again, as the `cave mcap` tools need it (docs/recording.md):
// `recover` writes what a damaged file still holds as a clean file (every chunk CRC'd, the
// summary and indexes rebuilt), `filter` keeps only some streams. What is written is what
// the reader recovers -- the header's profile and library, the schemas and channels, every
// recovered message in file order with its sequence, log and publish times, the metadata
// records -- so a replay of the result is the replay of the input (of the streams kept).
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
// or naming the input when its step log cannot be decoded where a channel had to be renamed.
McapRewriteResult rewrite_recording(const McapReader& in, const std::filesystem::path& out, const McapRewriteOptions& options = {});

}  // namespace cave
