#pragma once
// Writes an MCAP file as messages arrive. Messages are gathered into chunks; a chunk is
// closed, written and flushed (and fdatasync'ed, unless `sync` is off) when it spans
// `chunk_span` of log time, when it reaches `chunk_bytes`, or when `flush_due` finds it
// has been open for `chunk_span` of wall time -- so a crash or power loss loses at most
// the open chunk. close() (or the destructor) writes Data End, the summary and the footer.
#include <cstdio>
#include <filesystem>
#include <map>
#include <span>
#include <string>
#include <vector>

#include "cave/core/clock.hpp"
#include "cave/record/mcap.hpp"

namespace cave {

struct McapWriterOptions {
    std::string profile = "cave";
    std::string library = "cave-engine";
    Compression compression = Compression::none;
    int zstd_level = 3;
    Nanoseconds chunk_span = 250'000'000;  // log time (and wall time, see flush_due) per chunk
    std::size_t chunk_bytes = 4u << 20;  // uncompressed
    bool sync = true;  // fdatasync each chunk: power loss too loses <= one chunk
};

struct McapWriterStats {
    std::uint64_t messages = 0;
    std::uint64_t chunks = 0;
    std::uint64_t bytes_written = 0;
    std::uint64_t uncompressed_chunk_bytes = 0;
};

class McapWriter {
public:
    McapWriter(const std::filesystem::path& path, McapWriterOptions options = {});  // throws RecordError
    ~McapWriter();  // closes; errors there are logged, not thrown
    McapWriter(const McapWriter&) = delete;
    McapWriter& operator=(const McapWriter&) = delete;

    std::uint16_t add_schema(const std::string& name, const std::string& encoding, std::span<const std::uint8_t> data);
    std::uint16_t add_channel(std::uint16_t schema_id, const std::string& topic, const std::string& message_encoding,
                              const std::map<std::string, std::string>& metadata = {});
    void add_metadata(const std::string& name, const std::map<std::string, std::string>& values);
    // A file that made the session (the scenario, a config, the report), written at once
    // (outside the chunks, flushed) and indexed in the summary. log_time: when in the
    // session; create_time: the file's own time, 0 when unknown.
    void add_attachment(const std::string& name, const std::string& media_type, std::span<const std::uint8_t> data, Nanoseconds log_time,
                        Nanoseconds create_time = 0);

    void write(std::uint16_t channel, std::uint32_t sequence, Nanoseconds log_time, Nanoseconds publish_time, std::span<const std::uint8_t> data);

    // Closes the open chunk if it was opened at least chunk_span before `wall_now` (any
    // clock, as long as the same one is passed each time).
    void flush_due(Nanoseconds wall_now);
    void flush();  // closes the open chunk now
    void close();  // throws RecordError if the summary cannot be written

    const std::filesystem::path& path() const { return path_; }
    const McapWriterStats& stats() const { return stats_; }
    std::uint64_t last_log_time() const { return message_end_; }  // of the messages written so far (0: none)

private:
    struct ChunkIndexEntry {
        std::uint64_t start_time, end_time, offset, length;
        std::map<std::uint16_t, std::uint64_t> message_index_offsets;
        std::uint64_t message_index_length, compressed_size, uncompressed_size;
    };
    struct AttachmentIndexEntry {
        std::uint64_t offset, length, log_time, create_time, data_size;
        std::string name, media_type;
    };
    struct MetadataIndexEntry {
        std::uint64_t offset, length;
        std::string name;
    };
    void emit(std::span<const std::uint8_t> bytes);  // to the file, counted in the data CRC
    void emit_record(mcap::Op op, std::span<const std::uint8_t> content);
    void close_chunk();

    std::filesystem::path path_;
    McapWriterOptions options_;
    std::FILE* file_ = nullptr;
    std::uint64_t offset_ = 0;
    std::uint32_t data_crc_ = 0;
    bool closed_ = false;

    std::vector<std::vector<std::uint8_t>> schema_records_, channel_records_;  // for the summary
    std::vector<ChunkIndexEntry> chunk_index_;
    std::vector<MetadataIndexEntry> metadata_index_;
    std::vector<AttachmentIndexEntry> attachment_index_;
    std::map<std::uint16_t, std::uint64_t> channel_counts_;
    std::uint64_t message_start_ = 0, message_end_ = 0;
    std::uint32_t metadata_count_ = 0;

    // The open chunk.
    std::vector<std::uint8_t> chunk_records_;
    std::map<std::uint16_t, std::vector<std::pair<std::uint64_t, std::uint64_t>>> chunk_message_index_;
    std::uint64_t chunk_start_ = 0, chunk_end_ = 0;
    bool chunk_open_ = false;
    Nanoseconds chunk_opened_wall_ = -1;
    std::vector<std::uint8_t> scratch_, compressed_;

    McapWriterStats stats_;
};

}  // namespace cave
