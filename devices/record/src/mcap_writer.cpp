#include "cave/record/mcap_writer.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "cave/core/log.hpp"
#include "cave/record/bytes.hpp"
#include "cave/record/chunk_codec.hpp"
#include "cave/record/crc32.hpp"

namespace cave {

const char* to_string(Compression c) {
    switch (c) {
        case Compression::zstd: return "zstd";
        case Compression::lz4: return "lz4";
        case Compression::none: break;
    }
    return "";
}

std::optional<Compression> compression_named(const std::string& name) {
    if (name == "none") return Compression::none;
    if (name == "zstd") return Compression::zstd;
    if (name == "lz4") return Compression::lz4;
    return std::nullopt;
}

namespace {

std::vector<std::uint8_t> record(mcap::Op op, std::span<const std::uint8_t> content) {
    std::vector<std::uint8_t> r;
    r.reserve(content.size() + mcap::record_prefix);
    ByteWriter w(r);
    w.u8(static_cast<std::uint8_t>(op));
    w.u64(content.size());
    w.bytes(content);
    return r;
}

}  // namespace

McapWriter::McapWriter(const std::filesystem::path& path, McapWriterOptions options) : path_(path), options_(std::move(options)) {
    file_ = std::fopen(path.c_str(), "wb");
    if (!file_) throw RecordError(path.string() + ": cannot create: " + std::strerror(errno));
    emit(mcap::magic);
    std::vector<std::uint8_t> header;
    ByteWriter w(header);
    w.string(options_.profile);
    w.string(options_.library);
    emit_record(mcap::Op::header, header);
    if (std::fflush(file_) != 0) throw RecordError(path.string() + ": cannot write: " + std::strerror(errno));
}

McapWriter::~McapWriter() {
    try {
        close();
    } catch (const std::exception& e) {
        log_error("record", "{}", e.what());
    }
    if (file_) std::fclose(file_);
}

void McapWriter::emit(std::span<const std::uint8_t> bytes) {
    if (bytes.empty()) return;
    if (std::fwrite(bytes.data(), 1, bytes.size(), file_) != bytes.size())
        throw RecordError(path_.string() + ": write failed at offset " + std::to_string(offset_) + ": " + std::strerror(errno));
    data_crc_ = crc32_update(data_crc_, bytes);
    offset_ += bytes.size();
    stats_.bytes_written += bytes.size();
}

void McapWriter::emit_record(mcap::Op op, std::span<const std::uint8_t> content) {
    std::uint8_t prefix[mcap::record_prefix];
    prefix[0] = static_cast<std::uint8_t>(op);
    for (int i = 0; i < 8; ++i) prefix[1 + i] = static_cast<std::uint8_t>(static_cast<std::uint64_t>(content.size()) >> (8 * i));
    emit(prefix);
    emit(content);
}

std::uint16_t McapWriter::add_schema(const std::string& name, const std::string& encoding, std::span<const std::uint8_t> data) {
    const auto id = static_cast<std::uint16_t>(schema_records_.size() + 1);  // 0 means "no schema"
    std::vector<std::uint8_t> content;
    ByteWriter w(content);
    w.u16(id);
    w.string(name);
    w.string(encoding);
    w.u32(static_cast<std::uint32_t>(data.size()));
    w.bytes(data);
    emit_record(mcap::Op::schema, content);
    schema_records_.push_back(record(mcap::Op::schema, content));
    return id;
}

std::uint16_t McapWriter::add_channel(std::uint16_t schema_id, const std::string& topic, const std::string& message_encoding,
                                      const std::map<std::string, std::string>& metadata) {
    const auto id = static_cast<std::uint16_t>(channel_records_.size());
    std::vector<std::uint8_t> content;
    ByteWriter w(content);
    w.u16(id);
    w.u16(schema_id);
    w.string(topic);
    w.string(message_encoding);
    w.string_map(metadata);
    emit_record(mcap::Op::channel, content);
    channel_records_.push_back(record(mcap::Op::channel, content));
    channel_counts_[id] = 0;
    return id;
}

void McapWriter::add_metadata(const std::string& name, const std::map<std::string, std::string>& values) {
    std::vector<std::uint8_t> content;
    ByteWriter w(content);
    w.string(name);
    w.string_map(values);
    metadata_index_.push_back({offset_, content.size() + mcap::record_prefix, name});
    emit_record(mcap::Op::metadata, content);
    ++metadata_count_;
}

void McapWriter::add_attachment(const std::string& name, const std::string& media_type, std::span<const std::uint8_t> data, Nanoseconds log_time,
                                Nanoseconds create_time) {
    if (closed_ || !file_) throw RecordError(path_.string() + ": the recording is closed: cannot attach " + name);
    std::vector<std::uint8_t> content;
    ByteWriter w(content);
    w.u64(static_cast<std::uint64_t>(log_time));
    w.u64(static_cast<std::uint64_t>(create_time));
    w.string(name);
    w.string(media_type);
    w.u64(data.size());
    w.bytes(data);
    w.u32(crc32(content));
    attachment_index_.push_back({offset_, content.size() + mcap::record_prefix, static_cast<std::uint64_t>(log_time),
                                 static_cast<std::uint64_t>(create_time), data.size(), name, media_type});
    emit_record(mcap::Op::attachment, content);
    if (std::fflush(file_) != 0) throw RecordError(path_.string() + ": cannot write: " + std::strerror(errno));
}

void McapWriter::write(std::uint16_t channel, std::uint32_t sequence, Nanoseconds log_time, Nanoseconds publish_time,
                       std::span<const std::uint8_t> data) {
    const auto t = static_cast<std::uint64_t>(log_time);
    if (chunk_open_ && t >= chunk_start_ + static_cast<std::uint64_t>(options_.chunk_span)) close_chunk();
    if (!chunk_open_) {
        chunk_open_ = true;
        chunk_start_ = chunk_end_ = t;
        chunk_opened_wall_ = -1;
    }
    chunk_start_ = std::min(chunk_start_, t);
    chunk_end_ = std::max(chunk_end_, t);
    chunk_message_index_[channel].emplace_back(t, chunk_records_.size());
    ByteWriter w(chunk_records_);
    w.u8(static_cast<std::uint8_t>(mcap::Op::message));
    w.u64(2 + 4 + 8 + 8 + data.size());
    w.u16(channel);
    w.u32(sequence);
    w.u64(t);
    w.u64(static_cast<std::uint64_t>(publish_time));
    w.bytes(data);
    if (stats_.messages == 0 || t < message_start_) message_start_ = t;
    if (stats_.messages == 0 || t > message_end_) message_end_ = t;
    ++stats_.messages;
    ++channel_counts_[channel];
    if (chunk_records_.size() >= options_.chunk_bytes) close_chunk();
}

void McapWriter::flush_due(Nanoseconds wall_now) {
    if (!chunk_open_) return;
    if (chunk_opened_wall_ < 0) chunk_opened_wall_ = wall_now;
    if (wall_now - chunk_opened_wall_ >= options_.chunk_span) close_chunk();
}

void McapWriter::flush() {
    if (chunk_open_) close_chunk();
}

void McapWriter::close_chunk() {
    chunk_open_ = false;
    const std::uint32_t crc = crc32(chunk_records_);
    std::span<const std::uint8_t> body = chunk_records_;
    if (options_.compression != Compression::none) {
        try {
            compress_chunk(options_.compression, chunk_records_, compressed_, options_.zstd_level);
        } catch (const RecordError& e) {
            throw RecordError(path_.string() + ": " + e.what());
        }
        body = compressed_;
    }
    scratch_.clear();
    ByteWriter w(scratch_);
    w.u64(chunk_start_);
    w.u64(chunk_end_);
    w.u64(chunk_records_.size());
    w.u32(crc);
    w.string(to_string(options_.compression));
    w.u64(body.size());
    ChunkIndexEntry entry{};
    entry.start_time = chunk_start_;
    entry.end_time = chunk_end_;
    entry.offset = offset_;
    entry.length = mcap::record_prefix + scratch_.size() + body.size();
    entry.compressed_size = body.size();
    entry.uncompressed_size = chunk_records_.size();
    // One write for the chunk's head, one for its body: no copy of the body.
    std::uint8_t prefix[mcap::record_prefix];
    prefix[0] = static_cast<std::uint8_t>(mcap::Op::chunk);
    const std::uint64_t length = scratch_.size() + body.size();
    for (int i = 0; i < 8; ++i) prefix[1 + i] = static_cast<std::uint8_t>(length >> (8 * i));
    emit(prefix);
    emit(scratch_);
    emit(body);

    const std::uint64_t index_start = offset_;
    for (const auto& [channel, entries] : chunk_message_index_) {
        scratch_.clear();
        ByteWriter iw(scratch_);
        iw.u16(channel);
        iw.u32(static_cast<std::uint32_t>(entries.size() * 16));
        for (const auto& [time, at] : entries) {
            iw.u64(time);
            iw.u64(at);
        }
        entry.message_index_offsets[channel] = offset_;
        emit_record(mcap::Op::message_index, scratch_);
    }
    entry.message_index_length = offset_ - index_start;
    chunk_index_.push_back(std::move(entry));
    stats_.uncompressed_chunk_bytes += chunk_records_.size();
    ++stats_.chunks;
    chunk_records_.clear();
    chunk_message_index_.clear();
    if (std::fflush(file_) != 0) throw RecordError(path_.string() + ": cannot write: " + std::strerror(errno));
    if (options_.sync) ::fdatasync(::fileno(file_));
}

void McapWriter::close() {
    if (closed_ || !file_) return;
    closed_ = true;
    flush();
    std::vector<std::uint8_t> content;
    {
        ByteWriter w(content);
        w.u32(data_crc_);
    }
    emit_record(mcap::Op::data_end, content);

    // Summary: grouped records, each group's place noted for the Summary Offset section.
    const std::uint64_t summary_start = offset_;
    std::uint32_t summary_crc = 0;
    const auto emit_summary = [&](std::span<const std::uint8_t> bytes) {
        summary_crc = crc32_update(summary_crc, bytes);
        emit(bytes);
    };
    struct Group {
        mcap::Op op;
        std::uint64_t start, length;
    };
    std::vector<Group> groups;
    const auto group = [&](mcap::Op op, const std::vector<std::vector<std::uint8_t>>& records) {
        if (records.empty()) return;
        const std::uint64_t start = offset_;
        for (const auto& r : records) emit_summary(r);
        groups.push_back({op, start, offset_ - start});
    };
    group(mcap::Op::schema, schema_records_);
    group(mcap::Op::channel, channel_records_);
    {
        content.clear();
        ByteWriter w(content);
        w.u64(stats_.messages);
        w.u16(static_cast<std::uint16_t>(schema_records_.size()));
        w.u32(static_cast<std::uint32_t>(channel_records_.size()));
        w.u32(static_cast<std::uint32_t>(attachment_index_.size()));
        w.u32(metadata_count_);
        w.u32(static_cast<std::uint32_t>(chunk_index_.size()));
        w.u64(message_start_);
        w.u64(message_end_);
        w.u32(static_cast<std::uint32_t>(channel_counts_.size() * 10));
        for (const auto& [id, n] : channel_counts_) {
            w.u16(id);
            w.u64(n);
        }
        group(mcap::Op::statistics, {record(mcap::Op::statistics, content)});
    }
    std::vector<std::vector<std::uint8_t>> records;
    for (const ChunkIndexEntry& c : chunk_index_) {
        content.clear();
        ByteWriter w(content);
        w.u64(c.start_time);
        w.u64(c.end_time);
        w.u64(c.offset);
        w.u64(c.length);
        w.u32(static_cast<std::uint32_t>(c.message_index_offsets.size() * 10));
        for (const auto& [id, at] : c.message_index_offsets) {
            w.u16(id);
            w.u64(at);
        }
        w.u64(c.message_index_length);
        w.string(to_string(options_.compression));
        w.u64(c.compressed_size);
        w.u64(c.uncompressed_size);
        records.push_back(record(mcap::Op::chunk_index, content));
    }
    group(mcap::Op::chunk_index, records);
    records.clear();
    for (const AttachmentIndexEntry& a : attachment_index_) {
        content.clear();
        ByteWriter w(content);
        w.u64(a.offset);
        w.u64(a.length);
        w.u64(a.log_time);
        w.u64(a.create_time);
        w.u64(a.data_size);
        w.string(a.name);
        w.string(a.media_type);
        records.push_back(record(mcap::Op::attachment_index, content));
    }
    group(mcap::Op::attachment_index, records);
    records.clear();
    for (const MetadataIndexEntry& m : metadata_index_) {
        content.clear();
        ByteWriter w(content);
        w.u64(m.offset);
        w.u64(m.length);
        w.string(m.name);
        records.push_back(record(mcap::Op::metadata_index, content));
    }
    group(mcap::Op::metadata_index, records);

    const std::uint64_t summary_offset_start = offset_;
    for (const Group& g : groups) {
        content.clear();
        ByteWriter w(content);
        w.u8(static_cast<std::uint8_t>(g.op));
        w.u64(g.start);
        w.u64(g.length);
        emit_summary(record(mcap::Op::summary_offset, content));
    }
    content.clear();
    ByteWriter w(content);
    w.u8(static_cast<std::uint8_t>(mcap::Op::footer));
    w.u64(8 + 8 + 4);
    w.u64(summary_start);
    w.u64(summary_offset_start);
    summary_crc = crc32_update(summary_crc, content);
    w.u32(summary_crc);
    emit(content);
    emit(mcap::magic);
    if (std::fflush(file_) != 0) throw RecordError(path_.string() + ": cannot write: " + std::strerror(errno));
    if (options_.sync) ::fdatasync(::fileno(file_));
}

}  // namespace cave
