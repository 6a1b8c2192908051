#include "cave/record/session_recorder.hpp"

#include <cstdio>

#include "cave/record/sample_codec.hpp"

namespace cave {

namespace {
std::string join(const std::vector<std::string>& items) {
    std::string out;
    for (std::size_t i = 0; i < items.size(); ++i) out += (i ? "," : "") + items[i];
    return out;
}
}  // namespace

std::map<std::string, std::string> SessionMetadata::to_map() const {
    std::map<std::string, std::string> m = extra;
    m["scenario"] = scenario;
    m["seed"] = std::to_string(seed);
    m["trainee"] = trainee;
    m["engine_version"] = engine_version;
    for (const auto& [k, v] : config_hashes) m["config_hash." + k] = v;
    return m;
}

SessionMetadata SessionMetadata::from_map(const std::map<std::string, std::string>& m) {
    SessionMetadata s;
    for (const auto& [k, v] : m) {
        if (k == "scenario") s.scenario = v;
        else if (k == "seed") s.seed = std::strtoull(v.c_str(), nullptr, 10);
        else if (k == "trainee") s.trainee = v;
        else if (k == "engine_version") s.engine_version = v;
        else if (k.rfind("config_hash.", 0) == 0) s.config_hashes[k.substr(12)] = v;
        else s.extra[k] = v;
    }
    return s;
}

void validate_pseudonym(const std::string& p) {
    bool ok = !p.empty() && p.size() <= 32;
    for (char c : p) ok = ok && ((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '-' || c == '_');
    if (!ok)
        throw RecordError("trainee pseudonym '" + p +
                          "' refused: use 1-32 lower-case letters, digits, '-' or '_' (e.g. trainee-17); "
                          "recordings never hold a real name");
}

SessionRecorder::SessionRecorder(const std::filesystem::path& path, const std::vector<HubStream>& streams, const SessionMetadata& session,
                                 McapWriterOptions options)
    // The pseudonym is checked before the file exists, so a refused name leaves nothing behind.
    : writer_((session.trainee.empty() ? void() : validate_pseudonym(session.trainee), path), std::move(options)) {
    std::map<SampleKind, std::uint16_t> schema_of_kind;
    for (const HubStream& s : streams) {
        auto it = schema_of_kind.find(s.info.kind);
        if (it == schema_of_kind.end()) {
            const std::string text = sample_schema_text(s.info.kind);
            const auto id = writer_.add_schema(std::string("cave.") + to_string(s.info.kind), sample_encoding,
                                               std::span(reinterpret_cast<const std::uint8_t*>(text.data()), text.size()));
            it = schema_of_kind.emplace(s.info.kind, id).first;
        }
        char rate[32];
        std::snprintf(rate, sizeof rate, "%g", s.info.rate_hz);
        channel_of_stream_.push_back(writer_.add_channel(it->second, s.channel(), sample_encoding,
                                                         {{"device", s.device},
                                                          {"stream", s.info.name},
                                                          {"kind", to_string(s.info.kind)},
                                                          {"rate_hz", rate},
                                                          {"unit", s.info.unit},
                                                          {"elements", join(s.info.elements)},
                                                          {"alias", s.info.alias},
                                                          {"relative", s.info.relative ? "1" : "0"}}));
    }
    writer_.add_metadata("session", session.to_map());
}

void SessionRecorder::record(const Sample& s, const DepthFramePool& pool) {
    encode_sample(s, pool, scratch_);
    record(s, scratch_);
}

void SessionRecorder::record(const Sample& s, std::span<const std::uint8_t> payload) {
    writer_.write(channel_of_stream_.at(s.stream), s.sequence, s.host_time, s.device_time >= 0 ? s.device_time : s.host_time, payload);
}

void SessionRecorder::keep_step_log() {
    if (step_channel_ >= 0) return;
    const std::string text = step_record_schema_text();
    const auto schema =
        writer_.add_schema(step_log_schema, step_log_encoding, std::span(reinterpret_cast<const std::uint8_t*>(text.data()), text.size()));
    // No "device" in its metadata: replays do not take it for a device's stream.
    step_channel_ = writer_.add_channel(schema, step_log_topic, step_log_encoding, {{"cave", "step log"}});
}

void SessionRecorder::record_step(Nanoseconds step_end, Nanoseconds host_time, std::uint64_t digest,
                                  std::span<const std::pair<std::uint16_t, std::uint32_t>> delivered) {
    if (step_channel_ < 0) return;
    step_.step_end = step_end;
    step_.digest = digest;
    step_.delivered.clear();
    for (const auto& [stream, sequence] : delivered) step_.delivered.emplace_back(channel_of_stream_.at(stream), sequence);
    encode_step_record(step_, scratch_);
    writer_.write(static_cast<std::uint16_t>(step_channel_), steps_++, host_time, step_end, scratch_);
}

}  // namespace cave
