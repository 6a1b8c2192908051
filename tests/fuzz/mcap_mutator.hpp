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
#include <lz4frame.h>
#include <zstd.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <optional>
#include <random>
#include <span>
#include <string>
#include <vector>

#include "cave/record/crc32.hpp"
#include "cave/record/mcap.hpp"

namespace cave::fuzz {

namespace mcap_mutation {

using Bytes = std::vector<std::uint8_t>;

struct Record {
    std::uint8_t op = 0;
    Bytes content;
};

inline std::uint64_t get_u64(const std::uint8_t* p) {
    std::uint64_t v = 0;
    for (int i = 7; i >= 0; --i) v = (v << 8) | p[i];
    return v;
}
inline std::uint32_t get_u32(const std::uint8_t* p) {
    return static_cast<std::uint32_t>(p[0]) | static_cast<std::uint32_t>(p[1]) << 8 | static_cast<std::uint32_t>(p[2]) << 16 |
           static_cast<std::uint32_t>(p[3]) << 24;
}
inline void put_u64(Bytes& out, std::uint64_t v) {
    for (int i = 0; i < 8; ++i) out.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
}
inline void put_u32(Bytes& out, std::uint32_t v) {
    for (int i = 0; i < 4; ++i) out.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
}
inline void set_u64(std::uint8_t* p, std::uint64_t v) {
    for (int i = 0; i < 8; ++i) p[i] = static_cast<std::uint8_t>(v >> (8 * i));
}
inline void set_u32(std::uint8_t* p, std::uint32_t v) {
    for (int i = 0; i < 4; ++i) p[i] = static_cast<std::uint8_t>(v >> (8 * i));
}

// Records `op | u64 length | content` back to back; none if they do not tile the span.
inline std::optional<std::vector<Record>> split(std::span<const std::uint8_t> bytes) {
    std::vector<Record> records;
    std::size_t pos = 0;
    while (pos < bytes.size()) {
        if (bytes.size() - pos < mcap::record_prefix) return std::nullopt;
        const std::uint64_t len = get_u64(bytes.data() + pos + 1);
        if (len > bytes.size() - pos - mcap::record_prefix) return std::nullopt;
        const auto* begin = bytes.data() + pos + mcap::record_prefix;
        records.push_back({bytes[pos], Bytes(begin, begin + len)});
        pos += mcap::record_prefix + static_cast<std::size_t>(len);
    }
    return records;
}

inline void frame(const std::vector<Record>& records, Bytes& out) {
    for (const Record& r : records) {
        out.push_back(r.op);
        put_u64(out, r.content.size());
        out.insert(out.end(), r.content.begin(), r.content.end());
    }
}

// A chunk's content: u64 start, u64 end, u64 uncompressed size, u32 CRC, string
// compression, u64 length + records.
struct Chunk {
    std::uint64_t start = 0, end = 0;
    std::string compression;  // "", "zstd" or "lz4"
    std::vector<Record> records;
};

inline std::optional<Chunk> open_chunk(const Bytes& c) {
    if (c.size() < 40) return std::nullopt;
    Chunk chunk;
    chunk.start = get_u64(c.data());
    chunk.end = get_u64(c.data() + 8);
    const std::uint64_t uncompressed = get_u64(c.data() + 16);
    const std::uint32_t name_len = get_u32(c.data() + 28);
    if (name_len > c.size() - 40) return std::nullopt;
    const std::string compression(c.begin() + 32, c.begin() + 32 + name_len);
    const std::size_t body_at = 32 + name_len + 8;
    if (get_u64(c.data() + 32 + name_len) != c.size() - body_at) return std::nullopt;
    const std::span<const std::uint8_t> body(c.data() + body_at, c.size() - body_at);
    Bytes plain;
    if (uncompressed > (64u << 20)) return std::nullopt;
    if (compression == "zstd") {
        plain.resize(static_cast<std::size_t>(uncompressed));
        const std::size_t n = ZSTD_decompress(plain.data(), plain.size(), body.data(), body.size());
        if (ZSTD_isError(n) || n != plain.size()) return std::nullopt;
    } else if (compression == "lz4") {
        plain.resize(static_cast<std::size_t>(uncompressed));
        LZ4F_dctx* dctx = nullptr;
        if (LZ4F_isError(LZ4F_createDecompressionContext(&dctx, LZ4F_VERSION))) return std::nullopt;
        std::size_t out_size = plain.size(), in_size = body.size();
        const std::size_t left = LZ4F_decompress(dctx, plain.data(), &out_size, body.data(), &in_size, nullptr);
        LZ4F_freeDecompressionContext(dctx);
        if (LZ4F_isError(left) || left != 0 || out_size != plain.size()) return std::nullopt;
    } else if (compression.empty()) {
        plain.assign(body.begin(), body.end());
    } else {
        return std::nullopt;
    }
    auto records = split(plain);
    if (!records) return std::nullopt;
    chunk.records = std::move(*records);
    chunk.compression = compression;
    return chunk;
}

inline Bytes close_chunk(const Chunk& chunk) {
    Bytes plain;
    frame(chunk.records, plain);
    Bytes body;
    if (chunk.compression == "zstd") {
        body.resize(ZSTD_compressBound(plain.size()));
        const std::size_t n = ZSTD_compress(body.data(), body.size(), plain.data(), plain.size(), 1);
        body.resize(ZSTD_isError(n) ? 0 : n);
    } else if (chunk.compression == "lz4") {
        LZ4F_preferences_t prefs{};
        prefs.frameInfo.contentSize = plain.size();
        body.resize(LZ4F_compressFrameBound(plain.size(), &prefs));
        const std::size_t n = LZ4F_compressFrame(body.data(), body.size(), plain.data(), plain.size(), &prefs);
        body.resize(LZ4F_isError(n) ? 0 : n);
    } else {
        body = plain;
    }
    Bytes c;
    put_u64(c, chunk.start);
    put_u64(c, chunk.end);
    put_u64(c, plain.size());
    put_u32(c, crc32(plain));
    put_u32(c, static_cast<std::uint32_t>(chunk.compression.size()));
    c.insert(c.end(), chunk.compression.begin(), chunk.compression.end());
    put_u64(c, body.size());
    c.insert(c.end(), body.begin(), body.end());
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
    std::size_t pos = sizeof mcap::magic;
    std::size_t data_end = 0, summary = 0, summary_offsets = 0;
    while (pos + mcap::record_prefix <= file.size()) {
        const auto op = static_cast<mcap::Op>(file[pos]);
        const std::size_t len = static_cast<std::size_t>(get_u64(file.data() + pos + 1));
        if (op == mcap::Op::data_end && len == 4 && data_end == 0) {
            data_end = pos;
            set_u32(file.data() + pos + mcap::record_prefix, crc32(std::span<const std::uint8_t>(file.data(), pos)));
        } else if (data_end != 0 && op != mcap::Op::footer && summary == 0) {
            summary = pos;
        }
        if (data_end != 0 && op == mcap::Op::summary_offset && summary_offsets == 0) summary_offsets = pos;
        if (op == mcap::Op::footer && len == 20 && pos + mcap::record_prefix + len + sizeof mcap::magic == file.size()) {
            std::uint8_t* f = file.data() + pos + mcap::record_prefix;
            set_u64(f, summary);
            set_u64(f + 8, summary_offsets);
            const std::size_t covered_from = summary != 0 ? summary : pos;
            set_u32(f + 16, summary != 0 ? crc32(std::span<const std::uint8_t>(file.data() + covered_from, pos + 1 + 8 + 16 - covered_from)) : 0);
            return;
        }
        pos += mcap::record_prefix + len;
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
