#include "cave/record/mcap_rewrite.hpp"

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "cave/record/mcap_writer.hpp"
#include "cave/record/step_log.hpp"

namespace cave {

namespace {

McapRewriteResult write_recording(const McapReader& in, McapWriter& writer, const McapRewriteOptions& options) {
    McapRewriteResult result;
    std::map<std::uint16_t, std::uint16_t> schema_of;  // input schema id -> output
    std::map<std::uint16_t, std::uint16_t> channel_of;  // input channel id -> output
    std::optional<std::uint16_t> steps_in;
    for (const auto& [id, c] : in.channels()) {
        const bool is_step_log = c.topic == step_log_topic;
        if (!is_step_log && options.keep && !options.keep(c)) continue;
        std::uint16_t schema = 0;
        if (c.schema_id != 0) {
            if (const auto s = in.schemas().find(c.schema_id); s != in.schemas().end()) {
                auto [it, added] = schema_of.try_emplace(c.schema_id, 0);
                if (added) it->second = writer.add_schema(s->second.name, s->second.encoding, s->second.data);
                schema = it->second;
            }
        }
        channel_of[id] = writer.add_channel(schema, c.topic, c.message_encoding, c.metadata);
        if (is_step_log) steps_in = id;
        ++result.channels;
    }
    for (const auto& [name, values] : in.metadata()) writer.add_metadata(name, values);

    StepRecord step;
    std::vector<std::uint8_t> scratch;
    in.for_each_message([&](const McapMessage& m) {
        const auto it = channel_of.find(m.channel_id);
        if (it == channel_of.end()) {
            ++result.messages_dropped;
            return;
        }
        std::span<const std::uint8_t> payload = m.data;
        std::string error;
        if (steps_in && m.channel_id == *steps_in && decode_step_record(m.data, step, error)) {
            // The step log names channels by id: the new ids, the channels kept.
            std::vector<std::pair<std::uint16_t, std::uint32_t>> delivered;
            for (const auto& [channel, sequence] : step.delivered)
                if (const auto to = channel_of.find(channel); to != channel_of.end()) delivered.emplace_back(to->second, sequence);
            step.delivered = std::move(delivered);
            encode_step_record(step, scratch);
            payload = scratch;
            ++result.step_records_rewritten;
        }
        // An undecodable step record goes on as it was: the replay reports it where it is.
        writer.write(it->second, m.sequence, static_cast<Nanoseconds>(m.log_time), static_cast<Nanoseconds>(m.publish_time), payload);
        ++result.messages;
    });
    return result;
}

}  // namespace

McapRewriteResult rewrite_recording(const McapReader& in, const std::filesystem::path& out, const McapRewriteOptions& options) {
    std::error_code same_ec;
    if (std::filesystem::equivalent(in.path(), out, same_ec))
        throw RecordError(out.string() + ": is the input itself; write the result to another file");
    McapWriterOptions w;
    w.profile = in.profile().empty() ? w.profile : in.profile();
    w.library = in.library().empty() ? w.library : in.library();
    w.compression = options.compression;
    try {
        McapWriter writer(out, w);
        const McapRewriteResult result = write_recording(in, writer, options);
        writer.close();
        return result;
    } catch (const RecordError&) {
        std::error_code ec;
        std::filesystem::remove(out, ec);  // no half-written file left to be taken for a recording
        throw;
    }
}

}  // namespace cave
