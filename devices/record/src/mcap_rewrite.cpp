#include "cave/record/mcap_rewrite.hpp"

#include <map>
#include <optional>
#include <set>
#include <string>
#include <tuple>
#include <vector>

#include "cave/record/mcap_writer.hpp"
#include "cave/record/step_log.hpp"

namespace cave {

namespace {

// One input of a rewrite: which of its channels go out, under which ids.
struct Input {
    const McapReader& reader;
    std::map<std::uint16_t, std::uint16_t> channel_of;  // input channel id -> output
    std::optional<std::uint16_t> steps;  // its step log's channel, when that goes out
};

class Rewriter {
public:
    explicit Rewriter(McapWriter& writer) : writer_(writer) {}

    // The input's channels that `keep` takes (and its step log when `with_step_log`), with
    // their schemas; a schema two inputs share is written once.
    void add_channels(Input& in, const std::function<bool(const McapChannel&)>& keep, bool with_step_log) {
        for (const auto& [id, c] : in.reader.channels()) {
            const bool is_step_log = c.topic == step_log_topic;
            if (is_step_log ? !with_step_log : keep && !keep(c)) continue;
            std::uint16_t schema = 0;
            if (const auto s = in.reader.schemas().find(c.schema_id); c.schema_id != 0 && s != in.reader.schemas().end()) {
                auto [it, added] = schemas_.try_emplace(std::tie(s->second.name, s->second.encoding, s->second.data), 0);
                if (added) it->second = writer_.add_schema(s->second.name, s->second.encoding, s->second.data);
                schema = it->second;
            }
            in.channel_of[id] = writer_.add_channel(schema, c.topic, c.message_encoding, c.metadata);
            if (is_step_log) in.steps = id;
            ++result_.channels;
        }
    }

    void write(const Input& in, const McapMessage& m) {
        const auto it = in.channel_of.find(m.channel_id);
        if (it == in.channel_of.end()) {
            ++result_.messages_dropped;
            return;
        }
        std::span<const std::uint8_t> payload = m.data;
        std::string error;
        if (in.steps && m.channel_id == *in.steps && decode_step_record(m.data, step_, error)) {
            // The step log names channels by id: the new ids, the channels kept.
            std::vector<std::pair<std::uint16_t, std::uint32_t>> delivered;
            for (const auto& [channel, sequence] : step_.delivered)
                if (const auto to = in.channel_of.find(channel); to != in.channel_of.end()) delivered.emplace_back(to->second, sequence);
            step_.delivered = std::move(delivered);
            encode_step_record(step_, scratch_);
            payload = scratch_;
            ++result_.step_records_rewritten;
        }
        // An undecodable step record goes on as it was: the replay reports it where it is.
        writer_.write(it->second, m.sequence, static_cast<Nanoseconds>(m.log_time), static_cast<Nanoseconds>(m.publish_time), payload);
        ++result_.messages;
    }

    // The input's metadata records and attachments, as they were.
    void copy_records(const McapReader& in) {
        for (const auto& [name, values] : in.metadata()) writer_.add_metadata(name, values);
        for (const McapAttachment& a : in.attachments())
            writer_.add_attachment(a.name, a.media_type, a.data, static_cast<Nanoseconds>(a.log_time), static_cast<Nanoseconds>(a.create_time));
    }
    const McapRewriteResult& result() const { return result_; }

private:
    McapWriter& writer_;
    std::map<std::tuple<std::string, std::string, std::vector<std::uint8_t>>, std::uint16_t> schemas_;
    McapRewriteResult result_;
    StepRecord step_;
    std::vector<std::uint8_t> scratch_;
};

// Opens `out` for the inputs' header, runs `write`, closes; on any error removes `out`.
template <typename Write>
McapRewriteResult write_file(const std::vector<const McapReader*>& inputs, const std::filesystem::path& out, Compression compression, Write&& write) {
    for (const McapReader* in : inputs) {
        std::error_code ec;
        if (std::filesystem::equivalent(in->path(), out, ec))
            throw RecordError(out.string() + ": is an input itself; write the result to another file");
    }
    McapWriterOptions w;
    w.profile = inputs.front()->profile().empty() ? w.profile : inputs.front()->profile();
    w.library = inputs.front()->library().empty() ? w.library : inputs.front()->library();
    w.compression = compression;
    try {
        McapWriter writer(out, w);
        Rewriter rewriter(writer);
        write(rewriter);
        writer.close();
        return rewriter.result();
    } catch (const RecordError&) {
        std::error_code ec;
        std::filesystem::remove(out, ec);  // no half-written file left to be taken for a recording
        throw;
    }
}

}  // namespace

McapRewriteResult rewrite_recording(const McapReader& in, const std::filesystem::path& out, const McapRewriteOptions& options) {
    return write_file({&in}, out, options.compression, [&](Rewriter& rewriter) {
        Input input{in, {}, {}};
        rewriter.add_channels(input, options.keep, true);
        rewriter.copy_records(in);
        in.for_each_message([&](const McapMessage& m) { rewriter.write(input, m); });
    });
}

McapRewriteResult merge_recordings(const McapReader& a, const McapReader& b, const std::filesystem::path& out, Compression compression) {
    std::set<std::string> topics_a;
    for (const auto& [id, c] : a.channels()) topics_a.insert(c.topic);
    for (const auto& [id, c] : b.channels())
        if (c.topic != step_log_topic && topics_a.count(c.topic))
            throw RecordError(b.path().string() + ": has stream " + c.topic + " too, as " + a.path().string() +
                              " does; leave it out of one of them first (cave mcap filter)");
    return write_file({&a, &b}, out, compression, [&](Rewriter& rewriter) {
        Input in_a{a, {}, {}}, in_b{b, {}, {}};
        rewriter.add_channels(in_a, {}, true);
        rewriter.add_channels(in_b, {}, false);  // one step log: the first recording's
        rewriter.copy_records(a);
        rewriter.copy_records(b);
        // In log-time order; a tie goes to the first recording, each file's own order kept.
        McapCursor ca(a), cb(b);
        McapMessage ma{}, mb{};
        bool has_a = ca.next(ma), has_b = cb.next(mb);
        while (has_a || has_b) {
            if (has_a && (!has_b || ma.log_time <= mb.log_time)) {
                rewriter.write(in_a, ma);
                has_a = ca.next(ma);
            } else {
                rewriter.write(in_b, mb);
                has_b = cb.next(mb);
            }
        }
    });
}

}  // namespace cave
