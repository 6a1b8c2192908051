#include "cave/record/mcap_reader.hpp"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>

#include "cave/core/utf8.hpp"
#include "cave/record/chunk_codec.hpp"
#include "cave/record/bytes.hpp"
#include "cave/record/crc32.hpp"

namespace cave {

namespace {

std::string hex(std::uint64_t v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "0x%llx", static_cast<unsigned long long>(v));
    return buf;
}

bool known_op(std::uint8_t op) { return op >= 0x01 && op <= 0x0F; }

struct ChunkHead {
    std::uint64_t start, end, uncompressed_size;
    std::uint32_t crc;
    std::string compression;
    std::span<const std::uint8_t> body;
};

bool parse_chunk_head(std::span<const std::uint8_t> content, ChunkHead& h) {
    ByteReader r(content);
    h.start = r.u64();
    h.end = r.u64();
    h.uncompressed_size = r.u64();
    h.crc = r.u32();
    h.compression = r.string();
    h.body = r.bytes(r.u64());
    return r.at_end();
}

// A recording's names and metadata, made valid UTF-8 as they are read (MCAP's strings are
// UTF-8 by the spec, but a damaged or foreign file's need not be): they go into JSON --
// `cave replay-info --json`, a replayed session's report -- which cannot hold a bad byte.
std::string text(ByteReader& r) { return valid_utf8(r.string()); }
std::map<std::string, std::string> text_map(ByteReader& r) {
    std::map<std::string, std::string> out;
    for (auto& [k, v] : r.string_map()) out.emplace(valid_utf8(k), valid_utf8(std::move(v)));
    return out;
}

bool parse_schema(std::span<const std::uint8_t> content, McapSchema& s) {
    ByteReader r(content);
    s.id = r.u16();
    s.name = text(r);
    s.encoding = text(r);
    const auto data = r.bytes(r.u32());
    s.data.assign(data.begin(), data.end());
    return r.at_end() && s.id != 0;
}

bool parse_channel(std::span<const std::uint8_t> content, McapChannel& c) {
    ByteReader r(content);
    c.id = r.u16();
    c.schema_id = r.u16();
    c.topic = text(r);
    c.message_encoding = text(r);
    c.metadata = text_map(r);
    return r.at_end();
}

bool parse_metadata(std::span<const std::uint8_t> content, std::pair<std::string, std::map<std::string, std::string>>& m) {
    ByteReader r(content);
    m.first = text(r);
    m.second = text_map(r);
    return r.at_end();
}

bool parse_message_index(std::span<const std::uint8_t> content) {
    ByteReader r(content);
    r.u16();
    const std::uint32_t n = r.u32();
    r.bytes(n);
    return r.at_end() && n % 16 == 0;
}

struct MessageHead {
    std::uint16_t channel;
    std::uint32_t sequence;
    std::uint64_t log_time, publish_time;
    std::span<const std::uint8_t> data;
};

bool parse_message(std::span<const std::uint8_t> content, MessageHead& m) {
    ByteReader r(content);
    m.channel = r.u16();
    m.sequence = r.u32();
    m.log_time = r.u64();
    m.publish_time = r.u64();
    m.data = r.rest();
    return r.ok();
}

// Walks the records inside an (uncompressed) chunk; false if they do not parse exactly.
template <typename Visit>
bool walk_chunk_records(std::span<const std::uint8_t> records, Visit&& visit) {
    ByteReader r(records);
    while (r.remaining() > 0) {
        const std::uint8_t op = r.u8();
        const auto content = r.bytes(r.u64());
        if (!r.ok()) return false;
        if (!visit(op, content)) return false;
    }
    return true;
}

}  // namespace

McapReader::McapReader(const std::filesystem::path& path) : path_(path) {
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) throw RecordError(path.string() + ": cannot open: " + std::strerror(errno));
    struct stat st {};
    if (::fstat(fd, &st) != 0) {
        ::close(fd);
        throw RecordError(path.string() + ": cannot stat: " + std::strerror(errno));
    }
    size_ = static_cast<std::uint64_t>(st.st_size);
    if (size_ < sizeof mcap::magic) {
        ::close(fd);
        throw RecordError(path.string() + ": not an MCAP file (" + std::to_string(size_) + " bytes, shorter than the magic)");
    }
    void* p = ::mmap(nullptr, size_, PROT_READ, MAP_PRIVATE, fd, 0);
    ::close(fd);
    if (p == MAP_FAILED) throw RecordError(path.string() + ": cannot map: " + std::strerror(errno));
    data_ = static_cast<const std::uint8_t*>(p);
    mapped_ = true;
    if (std::memcmp(data_, mcap::magic, sizeof mcap::magic) != 0) {
        ::munmap(const_cast<std::uint8_t*>(data_), size_);
        data_ = nullptr;
        throw RecordError(path.string() + ": not an MCAP file (bad magic at offset 0)");
    }
    scan();
}

McapReader::McapReader(std::span<const std::uint8_t> bytes, const std::string& name) : path_(name) {
    data_ = bytes.data();
    size_ = bytes.size();
    if (size_ < sizeof mcap::magic || std::memcmp(data_, mcap::magic, sizeof mcap::magic) != 0)
        throw RecordError(name + ": not an MCAP file (bad magic at offset 0)");
    scan();
}

McapReader::~McapReader() {
    if (data_ && mapped_) ::munmap(const_cast<std::uint8_t*>(data_), size_);
}

bool McapReader::open_chunk(std::span<const std::uint8_t> content, std::vector<std::uint8_t>& scratch, std::span<const std::uint8_t>& records,
                            McapChunk& info) const {
    ChunkHead h;
    if (!parse_chunk_head(content, h)) return false;
    info.start_time = h.start;
    info.end_time = h.end;
    info.compression = h.compression;
    info.uncompressed_size = h.uncompressed_size;
    if (h.compression.empty()) {
        if (h.body.size() != h.uncompressed_size) return false;
        records = h.body;  // read in place: no copy
    } else {
        if (!decompress_chunk(h.compression, h.body, h.uncompressed_size, scratch)) return false;
        records = scratch;
    }
    return h.crc == 0 || crc32(records) == h.crc;
}

namespace {

// An attachment record: u64 log time, u64 create time, name, media type, u64 length + data,
// then a CRC of everything before it in the record (0: not computed).
enum class AttachmentParse { ok, malformed, bad_crc };
AttachmentParse parse_attachment(std::span<const std::uint8_t> content, McapAttachment& a) {
    ByteReader r(content);
    a.log_time = r.u64();
    a.create_time = r.u64();
    a.name = text(r);
    a.media_type = text(r);
    a.data = r.bytes(r.u64());
    const std::size_t covered = r.position();
    const std::uint32_t crc = r.u32();
    if (!r.at_end()) return AttachmentParse::malformed;
    return crc == 0 || crc == crc32(content.first(covered)) ? AttachmentParse::ok : AttachmentParse::bad_crc;
}

}  // namespace

bool McapReader::plausible_record_at(std::uint64_t at) const {
    if (size_ - at < mcap::record_prefix) return false;
    ByteReader r(std::span<const std::uint8_t>(data_ + at, static_cast<std::size_t>(size_ - at)));
    const std::uint8_t op = r.u8();
    const std::uint64_t len = r.u64();
    if (len > r.remaining()) return false;
    const auto content = r.bytes(len);
    switch (static_cast<mcap::Op>(op)) {
        case mcap::Op::schema: {
            McapSchema s;
            return parse_schema(content, s);
        }
        case mcap::Op::channel: {
            McapChannel c;
            return parse_channel(content, c) && !c.topic.empty();
        }
        case mcap::Op::metadata: {
            std::pair<std::string, std::map<std::string, std::string>> m;
            return parse_metadata(content, m);
        }
        case mcap::Op::message_index: return parse_message_index(content);
        case mcap::Op::attachment: {
            McapAttachment a;
            return parse_attachment(content, a) == AttachmentParse::ok;
        }
        case mcap::Op::chunk: {
            std::vector<std::uint8_t> scratch;
            std::span<const std::uint8_t> records;
            McapChunk info;
            return open_chunk(content, scratch, records, info);
        }
        case mcap::Op::data_end: {
            ByteReader d(content);
            const std::uint32_t crc = d.u32();
            return d.at_end() && crc != 0 && crc == crc32(std::span<const std::uint8_t>(data_, static_cast<std::size_t>(at)));
        }
        default: return false;
    }
}

bool McapReader::parse_top_level(std::uint8_t op, std::span<const std::uint8_t> content, std::uint64_t offset) {
    switch (static_cast<mcap::Op>(op)) {
        case mcap::Op::header: {
            ByteReader r(content);
            profile_ = text(r);
            library_ = text(r);
            return r.at_end() && offset == sizeof mcap::magic;
        }
        case mcap::Op::schema: {
            McapSchema s;
            if (!parse_schema(content, s)) return false;
            schemas_[s.id] = std::move(s);
            return true;
        }
        case mcap::Op::channel: {
            McapChannel c;
            if (!parse_channel(content, c)) return false;
            const std::uint16_t id = c.id;
            channels_.try_emplace(id, std::move(c));
            return true;
        }
        case mcap::Op::metadata: {
            std::pair<std::string, std::map<std::string, std::string>> m;
            if (!parse_metadata(content, m)) return false;
            metadata_.push_back(std::move(m));
            return true;
        }
        case mcap::Op::attachment: {
            McapAttachment a;
            a.offset = offset;
            const AttachmentParse parsed = parse_attachment(content, a);
            if (parsed == AttachmentParse::malformed) return false;
            if (parsed == AttachmentParse::bad_crc) {
                damage_.push_back({offset, "attachment " + a.name + " fails its CRC: skipped"});
                return true;  // the record's extent is known; the scan goes on after it
            }
            attachments_.push_back(std::move(a));
            return true;
        }
        case mcap::Op::message: {
            MessageHead m;
            if (!parse_message(content, m)) return false;
            loose_messages_.push_back(offset);
            auto& c = channels_[m.channel];
            if (c.message_count++ == 0) c.first_time = m.log_time;
            c.first_time = std::min(c.first_time, m.log_time);
            c.last_time = std::max(c.last_time, m.log_time);
            ++message_count_;
            return true;
        }
        case mcap::Op::chunk: {
            McapChunk info;
            info.offset = offset;
            info.length = mcap::record_prefix + content.size();
            std::vector<std::uint8_t> scratch;
            std::span<const std::uint8_t> records;
            if (!open_chunk(content, scratch, records, info)) {
                chunks_.push_back(info);
                damage_.push_back({offset, "chunk (" + std::to_string(content.size()) + " bytes) fails its CRC or does not decode: skipped"});
                return true;  // the record's extent is known; the scan goes on after it
            }
            // Count first, commit only if every record parses, so a chunk counts all or nothing.
            std::map<std::uint16_t, std::vector<std::uint64_t>> times;
            const bool parsed = walk_chunk_records(records, [&](std::uint8_t inner, std::span<const std::uint8_t> c) {
                if (inner == static_cast<std::uint8_t>(mcap::Op::message)) {
                    MessageHead m;
                    if (!parse_message(c, m)) return false;
                    times[m.channel].push_back(m.log_time);
                } else if (inner == static_cast<std::uint8_t>(mcap::Op::schema)) {
                    McapSchema s;
                    if (!parse_schema(c, s)) return false;
                    schemas_.try_emplace(s.id, std::move(s));
                } else if (inner == static_cast<std::uint8_t>(mcap::Op::channel)) {
                    McapChannel ch;
                    if (!parse_channel(c, ch)) return false;
                    const std::uint16_t id = ch.id;
                    auto [it, added] = channels_.try_emplace(id, std::move(ch));
                    if (!added && it->second.topic.empty()) {  // counted before its record was seen
                        it->second.topic = ch.topic;
                    }
                }
                return true;
            });
            if (!parsed) {
                chunks_.push_back(info);
                damage_.push_back({offset, "chunk passes its CRC but its records do not parse: skipped"});
                return true;
            }
            for (const auto& [id, ts] : times) {
                auto& c = channels_[id];
                for (std::uint64_t t : ts) {
                    if (c.message_count++ == 0) c.first_time = c.last_time = t;
                    c.first_time = std::min(c.first_time, t);
                    c.last_time = std::max(c.last_time, t);
                }
                info.message_count += ts.size();
            }
            message_count_ += info.message_count;
            info.ok = true;
            chunks_.push_back(info);
            return true;
        }
        case mcap::Op::message_index: return parse_message_index(content);
        default: return true;  // attachments and the like: nothing we need, skipped
    }
}

void McapReader::scan() {
    std::uint64_t pos = sizeof mcap::magic;
    bool data_end = false;
    while (pos < size_) {
        const std::uint64_t left = size_ - pos;
        std::uint8_t op = data_[pos];
        std::uint64_t len = 0;
        if (left >= mcap::record_prefix) {
            ByteReader r(std::span<const std::uint8_t>(data_ + pos + 1, 8));
            len = r.u64();
        }
        const bool complete = left >= mcap::record_prefix && len <= left - mcap::record_prefix;
        if (complete && op == static_cast<std::uint8_t>(mcap::Op::data_end)) {
            ByteReader d(std::span<const std::uint8_t>(data_ + pos + mcap::record_prefix, static_cast<std::size_t>(len)));
            const std::uint32_t crc = d.u32();
            if (d.at_end()) {
                const bool damaged_before = !damage_.empty();
                const bool crc_bad = crc != 0 && crc != crc32(std::span<const std::uint8_t>(data_, static_cast<std::size_t>(pos)));
                if (crc_bad && !damaged_before) damage_.push_back({pos, "data section CRC mismatch (a record outside the chunks is damaged)"});
                if (crc_bad) drop_loose_messages(pos);
                data_end_offset_ = pos;
                data_end = true;
                break;
            }
        }
        // A file without Data End ends in its footer; a "footer" anywhere else is damage.
        if (complete && op == static_cast<std::uint8_t>(mcap::Op::footer) && pos + mcap::footer_record_size + sizeof mcap::magic == size_) break;
        const bool misplaced_footer = op == static_cast<std::uint8_t>(mcap::Op::footer);
        const bool parsed = complete && known_op(op) && !misplaced_footer &&
                            parse_top_level(op, std::span<const std::uint8_t>(data_ + pos + mcap::record_prefix, static_cast<std::size_t>(len)), pos);
        if (parsed) {
            const std::uint64_t next = pos + mcap::record_prefix + len;
            // A damaged chunk's length may be the damaged part: trust it only if a record
            // (or the end of the file) follows where it says the chunk ends.
            const bool chunk_failed = op == static_cast<std::uint8_t>(mcap::Op::chunk) && !chunks_.empty() && !chunks_.back().ok;
            if (!chunk_failed || next == size_ || plausible_record_at(next)) {
                pos = next;
                continue;
            }
            chunks_.back().length = 0;  // its extent is unknown
        }
        // Garbage or a cut-off record: look for the next record that parses.
        std::uint64_t next = pos + 1;
        while (next < size_ && !plausible_record_at(next)) ++next;
        if (next >= size_) {
            if (!complete && known_op(op))
                damage_.push_back({pos, std::string("truncated: the last record (opcode ") + hex(op) + ") needs " + std::to_string(len) + " bytes, " +
                                            std::to_string(left < 9 ? 0 : left - 9) + " are left"});
            else damage_.push_back({pos, "unreadable bytes to the end of the file (" + std::to_string(left) + " bytes)"});
            break;
        }
        damage_.push_back({pos, "unreadable record (opcode " + hex(op) + ", length " + std::to_string(len) + "): skipped " +
                                    std::to_string(next - pos) + " bytes to the next record"});
        pos = next;
    }
    if (!data_end) {
        damage_.push_back({pos,
                           "no Data End record: the recording was not closed (a crash, or still being written); "
                           "the complete chunks before this offset are recovered"});
        return;
    }
    read_summary();
}

// Messages outside chunks have no CRC of their own: once the data section's CRC fails,
// any of them may be a damaged record of another kind, so none is trusted.
void McapReader::drop_loose_messages(std::uint64_t offset) {
    if (loose_messages_.empty()) return;
    for (std::uint64_t at : loose_messages_) {
        ByteReader r(std::span<const std::uint8_t>(data_ + at + 1, 8));
        MessageHead m;
        parse_message(std::span<const std::uint8_t>(data_ + at + mcap::record_prefix, static_cast<std::size_t>(r.u64())), m);
        auto it = channels_.find(m.channel);
        if (it != channels_.end() && it->second.message_count > 0) --it->second.message_count;
        --message_count_;
    }
    damage_.push_back(
        {offset, std::to_string(loose_messages_.size()) + " messages outside chunks dropped: they have no CRC and the data section's fails"});
    loose_messages_.clear();
}

void McapReader::read_summary() {
    const std::uint64_t data_end_size = mcap::record_prefix + 4;
    if (size_ < data_end_offset_ + data_end_size + mcap::footer_record_size + sizeof mcap::magic) {
        damage_.push_back({data_end_offset_ + data_end_size, "no footer after Data End: the summary is missing"});
        return;
    }
    const std::uint64_t footer = size_ - sizeof mcap::magic - mcap::footer_record_size;
    if (std::memcmp(data_ + size_ - sizeof mcap::magic, mcap::magic, sizeof mcap::magic) != 0)
        damage_.push_back({size_ - sizeof mcap::magic, "bad magic at the end of the file"});
    ByteReader f(std::span<const std::uint8_t>(data_ + footer, mcap::footer_record_size));
    const std::uint8_t op = f.u8();
    const std::uint64_t len = f.u64();
    const std::uint64_t summary_start = f.u64();
    const std::uint64_t summary_offset_start = f.u64();
    const std::uint32_t crc = f.u32();
    if (op != static_cast<std::uint8_t>(mcap::Op::footer) || len != 20) {
        damage_.push_back({footer, "no footer record before the closing magic: the summary cannot be found"});
        return;
    }
    if (summary_start == 0) return;  // a valid file without a summary
    if (summary_start < data_end_offset_ + data_end_size || summary_start > footer ||
        (summary_offset_start != 0 && (summary_offset_start < summary_start || summary_offset_start > footer))) {
        damage_.push_back({footer, "footer points outside the file's summary area"});
        return;
    }
    const auto covered = std::span<const std::uint8_t>(data_ + summary_start, static_cast<std::size_t>(footer + 1 + 8 + 16 - summary_start));
    if (crc != 0 && crc32(covered) != crc) {
        damage_.push_back({summary_start, "summary CRC mismatch: the summary is ignored, the data section was scanned instead"});
        return;
    }
    has_summary_ = true;
    // Cross-check the statistics with what the scan recovered.
    ByteReader r(std::span<const std::uint8_t>(data_ + summary_start, static_cast<std::size_t>(footer - summary_start)));
    while (r.remaining() > 0) {
        const std::uint64_t at = summary_start + r.position();
        const std::uint8_t rop = r.u8();
        const auto content = r.bytes(r.u64());
        if (!r.ok()) {
            damage_.push_back({at, "summary record does not parse"});
            return;
        }
        if (rop != static_cast<std::uint8_t>(mcap::Op::statistics)) continue;
        ByteReader s(content);
        const std::uint64_t messages = s.u64();
        if (s.ok() && messages != message_count_)
            damage_.push_back(
                {at, "the summary counts " + std::to_string(messages) + " messages, " + std::to_string(message_count_) + " were recovered"});
    }
}

void McapReader::for_each_message(FunctionRef<void(const McapMessage&)> visit, std::uint64_t from) const {
    std::vector<std::uint8_t> scratch;
    std::size_t loose = 0;
    const auto visit_record = [&](std::span<const std::uint8_t> content) {
        MessageHead m;
        if (!parse_message(content, m) || m.log_time < from) return;
        visit(McapMessage{m.channel, m.sequence, m.log_time, m.publish_time, m.data});
    };
    const auto loose_before = [&](std::uint64_t offset) {
        for (; loose < loose_messages_.size() && loose_messages_[loose] < offset; ++loose) {
            const std::uint64_t at = loose_messages_[loose];
            ByteReader r(std::span<const std::uint8_t>(data_ + at + 1, 8));
            visit_record(std::span<const std::uint8_t>(data_ + at + mcap::record_prefix, static_cast<std::size_t>(r.u64())));
        }
    };
    for (const McapChunk& c : chunks_) {
        loose_before(c.offset);
        if (!c.ok || c.end_time < from) continue;
        std::span<const std::uint8_t> records;
        McapChunk info;
        const auto content =
            std::span<const std::uint8_t>(data_ + c.offset + mcap::record_prefix, static_cast<std::size_t>(c.length - mcap::record_prefix));
        if (!open_chunk(content, scratch, records, info)) continue;
        walk_chunk_records(records, [&](std::uint8_t op, std::span<const std::uint8_t> inner) {
            if (op == static_cast<std::uint8_t>(mcap::Op::message)) visit_record(inner);
            return true;
        });
    }
    loose_before(~0ull);
}

bool McapCursor::open(std::size_t chunk) {
    chunk_ = chunk;
    records_ = {};
    pos_ = 0;
    for (; chunk_ < reader_.chunks_.size(); ++chunk_) {
        const McapChunk& c = reader_.chunks_[chunk_];
        if (!c.ok || c.end_time < from_) continue;
        McapChunk info;
        const auto content =
            std::span<const std::uint8_t>(reader_.data_ + c.offset + mcap::record_prefix, static_cast<std::size_t>(c.length - mcap::record_prefix));
        if (reader_.open_chunk(content, scratch_, records_, info)) return true;
    }
    return false;
}

void McapCursor::seek(std::uint64_t log_time) {
    from_ = log_time;
    open(0);
}

bool McapCursor::next(McapMessage& out) {
    while (chunk_ < reader_.chunks_.size()) {
        ByteReader r(records_.subspan(pos_));
        while (r.remaining() > 0) {
            const std::uint8_t op = r.u8();
            const auto content = r.bytes(r.u64());
            if (!r.ok()) break;
            pos_ += mcap::record_prefix + content.size();
            MessageHead m;
            if (op != static_cast<std::uint8_t>(mcap::Op::message) || !parse_message(content, m) || m.log_time < from_) continue;
            out = McapMessage{m.channel, m.sequence, m.log_time, m.publish_time, m.data};
            return true;
        }
        if (!open(chunk_ + 1)) return false;
    }
    return false;
}

}  // namespace cave
