#include "cave/record/mcap_rewrite.hpp"

#include <algorithm>
#include <cstdio>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <tuple>
#include <vector>

#include "cave/record/mcap_writer.hpp"
#include "cave/record/replay.hpp"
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

    void write(const Input& in, const McapMessage& m) { write_at(in, m, m.log_time, m.publish_time); }
    // With other times (a cut's, counted from its start).
    void write_at(const Input& in, const McapMessage& m, std::uint64_t log_time, std::uint64_t publish_time) {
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
        writer_.write(it->second, m.sequence, static_cast<Nanoseconds>(log_time), static_cast<Nanoseconds>(publish_time), payload);
        ++result_.messages;
    }
    // A step record of the cut's step log, already in the output's channel ids.
    void write_step(const Input& in, const McapMessage& m, const StepRecord& step) {
        encode_step_record(step, scratch_);
        writer_.write(in.channel_of.at(m.channel_id), m.sequence, static_cast<Nanoseconds>(m.log_time), step.step_end, scratch_);
        ++result_.messages;
        ++result_.step_records_rewritten;
    }
    McapWriter& writer() { return writer_; }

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

namespace {

std::string seconds_text(Nanoseconds t) {
    char text[32];
    std::snprintf(text, sizeof text, "%.3f", ns_to_seconds(t));
    return text;
}

// A message kept past its callback (a stream's last before the cut).
struct HeldMessage {
    McapMessage message{};
    std::vector<std::uint8_t> data;
};

}  // namespace

McapCutResult cut_recording(const McapReader& in, const std::filesystem::path& out, const McapCutOptions& options) {
    const std::string file = in.path().string();
    const auto steps = StepLog::read(in);
    const SessionMetadata session = recorded_session(in);
    const auto clock_it = session.extra.find("clock");
    McapCutResult result;
    result.clock = steps ? "steps" : clock_it != session.extra.end() && clock_it->second == "session" ? "session" : "first-message";
    const std::uint64_t start = recording_start(in);
    result.length = steps                       ? steps->covered_until()
                    : result.clock == "session" ? static_cast<Nanoseconds>(recording_end(in))
                                                : static_cast<Nanoseconds>(recording_end(in) - start);
    const Nanoseconds from = options.from, to = options.to.value_or(std::numeric_limits<Nanoseconds>::max());
    if (from < 0) throw RecordError(file + ": --from must not be negative");
    if (from >= result.length)
        throw RecordError(file + ": --from " + seconds_text(from) + " s is at or past the recording's end (" + seconds_text(result.length) + " s, " +
                          result.clock + " clock)");
    if (to <= from) throw RecordError(file + ": --to " + seconds_text(to) + " s is not after --from " + seconds_text(from) + " s");

    std::map<std::uint16_t, bool> relative;  // device streams by channel: relative (no state to carry)
    for (const RecordedStream& s : recorded_streams(in)) relative[s.channel] = s.info.relative;
    const auto step_channel = [&]() -> std::optional<std::uint16_t> {
        for (const auto& [id, c] : in.channels())
            if (c.topic == step_log_topic) return id;
        return std::nullopt;
    }();
    // When a message happened, on the cut's clock; none: past a step log's end.
    const auto time_of = [&](const McapMessage& m) -> std::optional<Nanoseconds> {
        if (steps) {
            if (step_channel && m.channel_id == *step_channel) return static_cast<Nanoseconds>(m.publish_time);
            return steps->delivered_at(m.channel_id, m.sequence);
        }
        return result.clock == "session" ? static_cast<Nanoseconds>(m.log_time) : static_cast<Nanoseconds>(m.log_time - start);
    };
    // In the interval: a step log's steps end in (from, to]; times are in [from, to).
    const auto inside = [&](Nanoseconds t) { return steps ? t > from && t <= to : t >= from && t < to; };
    const auto before = [&](Nanoseconds t) { return steps ? t <= from : t < from; };

    // The state: each stream's last message before the cut.
    std::map<std::uint16_t, HeldMessage> state;
    in.for_each_message([&](const McapMessage& m) {
        const auto r = relative.find(m.channel_id);
        if (r == relative.end() || r->second) return;
        const auto t = time_of(m);
        if (!t || !before(*t)) return;
        HeldMessage& h = state[m.channel_id];
        h.data.assign(m.data.begin(), m.data.end());
        h.message = m;
    });
    result.state_messages = state.size();

    // Times in the cut: a session clock's count from `from`; host times stay.
    const auto shifted = [&](std::uint64_t t) { return t >= static_cast<std::uint64_t>(from) ? t - static_cast<std::uint64_t>(from) : 0; };
    result.written = write_file({&in}, out, options.compression, [&](Rewriter& rewriter) {
        Input input{in, {}, {}};
        rewriter.add_channels(input, {}, true);
        rewriter.copy_records(in);
        rewriter.writer().add_metadata("cut", {{"source", in.path().filename().string()},
                                               {"from_s", seconds_text(from)},
                                               {"to_s", options.to ? seconds_text(*options.to) : std::string("end")},
                                               {"clock", result.clock}});
        for (auto& [channel, h] : state) {
            McapMessage m = h.message;
            m.data = h.data;
            if (result.clock == "session") rewriter.write_at(input, m, 0, 0);
            else if (result.clock == "first-message")
                rewriter.write_at(input, m, start + static_cast<std::uint64_t>(from), start + static_cast<std::uint64_t>(from));
            else rewriter.write(input, m);  // the step log delivers it in the first step
        }
        bool first_step = true;
        StepRecord step;
        std::string error;
        in.for_each_message([&](const McapMessage& m) {
            const auto t = time_of(m);
            if (!t || !inside(*t)) return;
            if (step_channel && m.channel_id == *step_channel) {
                if (!decode_step_record(m.data, step, error)) return;  // an undecodable record ends the log there (StepLog::read)
                step.step_end -= from;
                step.digest = 0;  // not known: the digest runs over the whole session
                std::vector<std::pair<std::uint16_t, std::uint32_t>> delivered;
                for (const auto& [channel, sequence] : step.delivered)
                    if (const auto to_id = input.channel_of.find(channel); to_id != input.channel_of.end())
                        delivered.emplace_back(to_id->second, sequence);
                if (first_step) {
                    // The carried state comes in the cut's first step.
                    for (const auto& [channel, h] : state) {
                        const std::uint16_t id = input.channel_of.at(channel);
                        const bool listed = std::any_of(delivered.begin(), delivered.end(), [&](const auto& d) { return d.first == id; });
                        if (!listed) delivered.emplace_back(id, h.message.sequence);
                    }
                    std::sort(delivered.begin(), delivered.end());
                    first_step = false;
                }
                step.delivered = std::move(delivered);
                rewriter.write_step(input, m, step);
                return;
            }
            if (result.clock == "session") rewriter.write_at(input, m, shifted(m.log_time), shifted(m.publish_time));
            else rewriter.write(input, m);
        });
    });
    return result;
}

}  // namespace cave
