#pragma once
// A chunk's records compressed and decompressed as MCAP names the codecs ("" none, "zstd",
// "lz4": one LZ4 frame with its content size in the header), in one place for the writer,
// the reader and the fuzzers' recording mutator.
#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

#include "cave/record/mcap.hpp"

namespace cave {

// `records` compressed by `c` into `out` (for none, a copy). Throws RecordError saying which
// codec failed ("zstd: ...").
void compress_chunk(Compression c, std::span<const std::uint8_t> records, std::vector<std::uint8_t>& out, int zstd_level = 3);

// A chunk body compressed as `compression` says, decompressed into `out` when it holds
// exactly `uncompressed_size` bytes; false otherwise: an unknown codec, a damaged frame, or a
// size claim beyond 1 GiB or the codec's best ratio (zstd ~1:43000, LZ4 ~1:255), which is
// refused before anything is allocated.
bool decompress_chunk(std::string_view compression, std::span<const std::uint8_t> body, std::uint64_t uncompressed_size,
                      std::vector<std::uint8_t>& out);

}  // namespace cave
