#pragma once
// Reads an MCAP file -- ours or anyone's that keeps to the spec -- and recovers what a
// damaged one still holds. Opening scans the data section record by record: every chunk's
// CRC is checked (after decompression); a chunk that fails is reported with its file
// offset and skipped; a record whose length runs past the end (a truncated file) ends the
// scan; garbage where a record should be (a damaged length or opcode) is reported and the
// scan resynchronises on the next record that parses. The summary, when present and its
// CRC valid, is cross-checked against what the scan found. Nothing here throws for damage;
// only a file that cannot be opened or is not MCAP at all throws RecordError.
#include <cstdint>
#include <filesystem>
#include <map>
#include <span>
#include <string>
#include <vector>

#include "cave/core/function_ref.hpp"
#include "cave/record/mcap.hpp"

namespace cave {

struct McapDamage {
    std::uint64_t offset;  // where in the file
    std::string what;
};

struct McapSchema {
    std::uint16_t id = 0;
    std::string name, encoding;
    std::vector<std::uint8_t> data;
};

struct McapChannel {
    std::uint16_t id = 0, schema_id = 0;
    std::string topic, message_encoding;
    std::map<std::string, std::string> metadata;
    std::uint64_t message_count = 0;  // recovered
    std::uint64_t first_time = 0, last_time = 0;  // log times of the recovered messages
};

struct McapChunk {
    std::uint64_t offset = 0, length = 0;  // the chunk record in the file
    std::uint64_t start_time = 0, end_time = 0;
    std::uint64_t message_count = 0;
    std::string compression;
    std::uint64_t uncompressed_size = 0;
    bool ok = false;  // CRC valid and every record inside parsed
};

// A file that made the session (the scenario, a config, the report), as MCAP keeps it:
// outside the chunks, with a CRC of its own.
struct McapAttachment {
    std::string name, media_type;
    std::uint64_t log_time = 0, create_time = 0;
    std::uint64_t offset = 0;  // the record in the file
    std::span<const std::uint8_t> data;  // into the file: valid while the reader lives
};

struct McapMessage {
    std::uint16_t channel_id;
    std::uint32_t sequence;
    std::uint64_t log_time;
    std::uint64_t publish_time;
    std::span<const std::uint8_t> data;  // valid during the callback
};

class McapReader {
public:
    explicit McapReader(const std::filesystem::path& path);  // throws RecordError
    // Reads bytes already in memory (kept by the caller for the reader's lifetime);
    // `name` is what messages call it.
    McapReader(std::span<const std::uint8_t> bytes, const std::string& name);
    ~McapReader();
    McapReader(const McapReader&) = delete;
    McapReader& operator=(const McapReader&) = delete;

    const std::filesystem::path& path() const { return path_; }
    std::uint64_t file_size() const { return size_; }
    const std::string& profile() const { return profile_; }
    const std::string& library() const { return library_; }
    const std::map<std::uint16_t, McapSchema>& schemas() const { return schemas_; }
    const std::map<std::uint16_t, McapChannel>& channels() const { return channels_; }
    const std::vector<std::pair<std::string, std::map<std::string, std::string>>>& metadata() const { return metadata_; }
    const std::vector<McapChunk>& chunks() const { return chunks_; }
    // The attachments whose CRC checks, in file order (one that fails is reported as damage).
    const std::vector<McapAttachment>& attachments() const { return attachments_; }
    const std::vector<McapDamage>& damage() const { return damage_; }
    bool has_summary() const { return has_summary_; }  // a footer and a summary whose CRC checks
    std::uint64_t message_count() const { return message_count_; }  // recovered
    bool intact() const { return damage_.empty() && has_summary_; }

    // Every recovered message in file order (chunk by chunk; within a chunk as written).
    // Damaged chunks are skipped. Messages whose log_time is below `from` are skipped
    // without being decoded past their header; chunks that end before it are not opened.
    void for_each_message(FunctionRef<void(const McapMessage&)> visit, std::uint64_t from = 0) const;

private:
    friend class McapCursor;
    void scan();
    void read_summary();
    void drop_loose_messages(std::uint64_t offset);
    bool parse_top_level(std::uint8_t op, std::span<const std::uint8_t> content, std::uint64_t offset);
    bool open_chunk(std::span<const std::uint8_t> content, std::vector<std::uint8_t>& scratch, std::span<const std::uint8_t>& records,
                    McapChunk& info) const;
    bool plausible_record_at(std::uint64_t at) const;

    std::filesystem::path path_;
    const std::uint8_t* data_ = nullptr;
    std::uint64_t size_ = 0;
    bool mapped_ = false;  // data_ is our mmap (else the caller's bytes)
    std::string profile_, library_;
    std::map<std::uint16_t, McapSchema> schemas_;
    std::map<std::uint16_t, McapChannel> channels_;
    std::vector<std::pair<std::string, std::map<std::string, std::string>>> metadata_;
    std::vector<McapChunk> chunks_;
    std::vector<McapAttachment> attachments_;
    std::vector<std::uint64_t> loose_messages_;  // offsets of Message records outside chunks
    std::vector<McapDamage> damage_;
    std::uint64_t data_end_offset_ = 0;
    bool has_summary_ = false;
    std::uint64_t message_count_ = 0;
};

// Walks the recovered messages one at a time, chunk by chunk (one decompressed chunk in
// memory): what a replay needs. Messages outside chunks (which our writer never makes)
// are not visited; for_each_message does visit them.
class McapCursor {
public:
    explicit McapCursor(const McapReader& reader, std::uint64_t from = 0) : reader_(reader) { seek(from); }
    bool next(McapMessage& out);  // false at the end
    void seek(std::uint64_t log_time);  // the next message is the first at or after log_time

private:
    bool open(std::size_t chunk);
    const McapReader& reader_;
    std::size_t chunk_ = 0;
    std::vector<std::uint8_t> scratch_;
    std::span<const std::uint8_t> records_;
    std::size_t pos_ = 0;
    std::uint64_t from_ = 0;
};

}  // namespace cave
