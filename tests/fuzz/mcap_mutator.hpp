#pragma once
// Structure-aware mutation for recordings (MCAP): a byte flip inside a chunk fails the
// chunk's CRC or its zstd frame, so a byte-level fuzzer mostly explores the reader's
// "damaged chunk: skipped" path and never what the decoders behind it do with a message
// that is well framed but wrong. This mutator works on records: it splits the file into
// its top-level records, opens a chunk (zstd, lz4 or uncompressed), and changes one thing --
// a message's or another record's content (through the byte mutator, the length fixed up),
// a record deleted, duplicated or moved, a chunk's time range, the file cut at a record
// boundary as a crash would -- then frames it all again with correct lengths, chunk CRCs
// and sizes, the Data End CRC and the footer's summary CRC. The reader then takes the file
// as undamaged and hands every message to the code behind it. One call in eight, and any
// input that does not split into records, goes to the byte mutator unchanged, so the
// damage paths keep their share.
//
// Header-only and independent of libFuzzer: the byte mutator is a parameter, so the unit
// tests (tests/fuzz/mutator_test.cpp) drive it with their own.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <optional>
#include <random>
#include <span>
#include <string>
#include <vector>

#include "cave/record/bytes.hpp"
#include "cave/record/chunk_codec.hpp"
#include "cave/record/crc32.hpp"
#include "cave/record/mcap.hpp"

namespace cave::fuzz {

namespace mcap_mutation {

using Bytes = std::vector<std::uint8_t>;

struct Record {
    std::uint8_t op = 0;
    Bytes content;
};

// Records `op | u64 length | content` back to back; none if they do not tile the span.
inline std::optional<std::vector<Record>> split(std::span<const std::uint8_t> bytes) {
    std::vector<Record> records;
    ByteReader r(bytes);
    while (r.remaining() > 0) {
        const std::uint8_t op = r.u8();
        const auto content = r.bytes(r.u64());
        if (!r.ok()) return std::nullopt;
        records.push_back({op, Bytes(content.begin(), content.end())});
    }
    return records;
}

inline void frame(const std::vector<Record>& records, Bytes& out) {
    ByteWriter w(out);
    for (const Record& r : records) {
        w.u8(r.op);
        w.u64(r.content.size());
        w.bytes(r.content);
    }
}

// A chunk's content: u64 start, u64 end, u64 uncompressed size, u32 CRC, string
// compression, u64 length + records.
struct Chunk {
    std::uint64_t start = 0, end = 0;
    std::string compression;  // as MCAP names it: "", "zstd" or "lz4"
    std::vector<Record> records;
};

inline std::optional<Chunk> open_chunk(const Bytes& c) {
    ByteReader r(c);
    Chunk chunk;
    chunk.start = r.u64();
    chunk.end = r.u64();
    const std::uint64_t uncompressed = r.u64();
    (void)r.u32();  // the CRC: made anew when the chunk is closed
    chunk.compression = r.string();
    const auto body = r.bytes(r.u64());
    Bytes plain;
    if (!r.at_end() || uncompressed > (64u << 20) || !decompress_chunk(chunk.compression, body, uncompressed, plain)) return std::nullopt;
    auto records = split(plain);
    if (!records) return std::nullopt;
    chunk.records = std::move(*records);
    return chunk;
}

inline Bytes close_chunk(const Chunk& chunk) {
    Bytes plain;
    frame(chunk.records, plain);
    Bytes body;
    try {
        compress_chunk(chunk.compression.empty() ? Compression::none : compression_named(chunk.compression).value_or(Compression::none), plain, body,
                       1);
    } catch (const RecordError&) {
        body.clear();  // a body that does not decode: the reader's damage path, which is fine too
    }
    Bytes c;
    ByteWriter w(c);
    w.u64(chunk.start);
    w.u64(chunk.end);
    w.u64(plain.size());
    w.u32(crc32(plain));
    w.string(chunk.compression);
    w.u64(body.size());
    w.bytes(body);
    return c;
}

// The record's content through the byte mutator, with room to grow.
template <typename ByteMutator>
void mutate_content(Bytes& content, ByteMutator& bytes, std::minstd_rand& rng) {
    const std::size_t size = content.size();
    content.resize(size + 1 + rng() % 64);
    if (size == 0) {
        content[0] = static_cast<std::uint8_t>(rng());
        content.resize(1);
        return;
    }
    content.resize(std::min(bytes(content.data(), size, content.size()), content.size()));
}

// Deletes, duplicates or moves one of `records`; false if there are too few.
inline bool reorder(std::vector<Record>& records, std::minstd_rand& rng) {
    if (records.size() < 2) return false;
    const std::size_t i = rng() % records.size();
    const std::ptrdiff_t at = static_cast<std::ptrdiff_t>(i);
    switch (rng() % 3) {
        case 0: records.erase(records.begin() + at); break;
        case 1: records.insert(records.begin() + at, Record(records[i])); break;
        default: std::swap(records[i], records[rng() % records.size()]);
    }
    return true;
}

// The file's CRCs as the reader checks them: Data End covers every byte before it; the
// footer's covers the summary from its start through the footer's own fields.
inline void seal(Bytes& file) {
    ByteWriter patch(file);
    std::size_t pos = sizeof mcap::magic;
    std::size_t data_end = 0, summary = 0, summary_offsets = 0;
    while (pos + mcap::record_prefix <= file.size()) {
        const auto op = static_cast<mcap::Op>(file[pos]);
        const auto len = static_cast<std::size_t>(ByteReader(std::span<const std::uint8_t>(file).subspan(pos + 1, 8)).u64());
        const std::size_t content = pos + mcap::record_prefix;
        if (op == mcap::Op::data_end && len == 4 && data_end == 0) {
            data_end = pos;
            patch.patch_u32(content, crc32(std::span<const std::uint8_t>(file.data(), pos)));
        } else if (data_end != 0 && op != mcap::Op::footer && summary == 0) {
            summary = pos;
        }
        if (data_end != 0 && op == mcap::Op::summary_offset && summary_offsets == 0) summary_offsets = pos;
        if (op == mcap::Op::footer && len == 20 && content + len + sizeof mcap::magic == file.size()) {
            patch.patch_u64(content, summary);
            patch.patch_u64(content + 8, summary_offsets);
            const std::size_t covered_from = summary != 0 ? summary : pos;
            patch.patch_u32(content + 16,
                            summary != 0 ? crc32(std::span<const std::uint8_t>(file.data() + covered_from, pos + 1 + 8 + 16 - covered_from)) : 0);
            return;
        }
        pos = content + len;
    }
}

}  // namespace mcap_mutation

// Mutates the recording in data[0, size) in place (up to max_size bytes); returns the new
// size. `bytes(data, size, max_size) -> size` is the fallback byte mutator.
template <typename ByteMutator>
std::size_t mutate_mcap(std::uint8_t* data, std::size_t size, std::size_t max_size, unsigned seed, ByteMutator&& bytes) {
    using namespace mcap_mutation;
    std::minstd_rand rng(seed == 0 ? 1u : seed);
    constexpr std::size_t m = sizeof mcap::magic;
    if (rng() % 8 == 0 || size < 2 * m || std::memcmp(data, mcap::magic, m) != 0) return bytes(data, size, max_size);
    const bool closed = std::memcmp(data + size - m, mcap::magic, m) == 0;
    auto records = split(std::span<const std::uint8_t>(data + m, size - m - (closed ? m : 0)));
    if (!records || records->empty()) return bytes(data, size, max_size);

    std::vector<std::size_t> chunks;
    for (std::size_t i = 0; i < records->size(); ++i)
        if ((*records)[i].op == static_cast<std::uint8_t>(mcap::Op::chunk)) chunks.push_back(i);
    bool cut = false;
    const auto action = static_cast<unsigned>(rng() % 10);
    if (action < 6 && !chunks.empty()) {  // inside a chunk: most of a recording is there
        Record& r = (*records)[chunks[rng() % chunks.size()]];
        auto chunk = open_chunk(r.content);
        if (!chunk || chunk->records.empty()) return bytes(data, size, max_size);
        if (action < 4) {
            mutate_content(chunk->records[rng() % chunk->records.size()].content, bytes, rng);
        } else if (action == 4) {
            if (!reorder(chunk->records, rng)) return bytes(data, size, max_size);
        } else {
            (rng() % 2 == 0 ? chunk->start : chunk->end) += rng() % 2 == 0 ? 1'000'000'000ull : ~0ull;
        }
        r.content = close_chunk(*chunk);
    } else if (action < 8) {  // a schema, channel, metadata, summary record...
        mutate_content((*records)[rng() % records->size()].content, bytes, rng);
    } else if (action == 8) {
        if (!reorder(*records, rng)) return bytes(data, size, max_size);
    } else {  // a crash: the file ends at a record boundary, without its summary
        records->resize(1 + rng() % records->size());
        cut = true;
    }

    Bytes file(mcap::magic, mcap::magic + m);
    frame(*records, file);
    if (closed && !cut) file.insert(file.end(), mcap::magic, mcap::magic + m);
    seal(file);
    if (file.size() > max_size) return bytes(data, size, max_size);
    std::memcpy(data, file.data(), file.size());
    return file.size();
}

}  // namespace cave::fuzz
