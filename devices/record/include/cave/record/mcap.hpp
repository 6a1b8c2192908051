#pragma once
// MCAP (https://mcap.dev/spec), written and read by our own code from the public
// specification: magic, then records `opcode u8 | length u64 | content`, all little-endian.
// Our files: Header; Schema and Channel records at top level (so a linear scan finds them
// even when a chunk is damaged); Chunks of Messages each followed by its Message Index
// records; Metadata; Data End with the data section's CRC; a Summary (schemas, channels,
// statistics, chunk and metadata indexes), Summary Offsets, Footer with the summary CRC.
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>

namespace cave {

namespace mcap {

inline constexpr std::uint8_t magic[8] = {0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'};

enum class Op : std::uint8_t {
    header = 0x01,
    footer = 0x02,
    schema = 0x03,
    channel = 0x04,
    message = 0x05,
    chunk = 0x06,
    message_index = 0x07,
    chunk_index = 0x08,
    attachment = 0x09,
    attachment_index = 0x0A,
    statistics = 0x0B,
    metadata = 0x0C,
    metadata_index = 0x0D,
    summary_offset = 0x0E,
    data_end = 0x0F,
};

inline constexpr std::size_t record_prefix = 9;  // opcode + u64 length
inline constexpr std::size_t footer_record_size = 29;  // prefix + u64 + u64 + u32

}  // namespace mcap

// A chunk's compression: none, zstd (small files) or lz4 (LZ4 frames: the least CPU for
// the recorder, the default of live sessions). MCAP names them "", "zstd", "lz4".
enum class Compression { none, zstd, lz4 };
const char* to_string(Compression c);
// "none", "zstd", "lz4" (a command line's spelling); none for anything else.
std::optional<Compression> compression_named(const std::string& name);

// A recording that cannot be written or opened at all. Damage inside a readable file is
// not an exception: the reader reports it and recovers the rest.
class RecordError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

}  // namespace cave
