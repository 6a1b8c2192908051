#include "recording_info.hpp"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <fstream>
#include <map>

#include "cave/record/step_log.hpp"
#include "cave/record/replay.hpp"

namespace cave {

Json recording_info(const McapReader& r) {
    struct Gaps {
        bool seen = false;
        std::uint32_t last_sequence = 0;
        std::uint64_t last_time = 0;
        std::uint64_t sequence_gaps = 0, missing = 0, max_interval = 0;
    };
    std::map<std::uint16_t, Gaps> gaps;
    r.for_each_message([&](const McapMessage& m) {
        Gaps& g = gaps[m.channel_id];
        if (g.seen) {
            if (m.sequence != g.last_sequence + 1) {
                ++g.sequence_gaps;
                if (m.sequence > g.last_sequence) g.missing += m.sequence - g.last_sequence - 1;
            }
            if (m.log_time > g.last_time) g.max_interval = std::max(g.max_interval, m.log_time - g.last_time);
        }
        g.seen = true;
        g.last_sequence = m.sequence;
        g.last_time = m.log_time;
    });
    const std::uint64_t start = recording_start(r), end = recording_end(r);
    Json info;
    info["file"] = r.path().string();
    info["size_bytes"] = r.file_size();
    info["profile"] = r.profile();
    info["library"] = r.library();
    info["intact"] = r.intact();
    info["summary"] = r.has_summary();
    info["messages"] = r.message_count();
    info["start_ns"] = start;
    info["end_ns"] = end;
    info["duration_s"] = r.message_count() ? ns_to_seconds(static_cast<Nanoseconds>(end - start)) : 0.0;
    std::size_t damaged = 0;
    for (const McapChunk& c : r.chunks()) damaged += c.ok ? 0 : 1;
    info["chunks"] = {{"total", r.chunks().size()}, {"damaged", damaged}};
    info["attachments"] = Json::array();
    for (const McapAttachment& a : r.attachments())
        info["attachments"].push_back({{"name", a.name}, {"media_type", a.media_type}, {"size_bytes", a.data.size()}});
    Json metadata = Json::object();
    for (const auto& [name, values] : r.metadata()) metadata[name] = values;
    info["metadata"] = metadata;
    info["streams"] = Json::array();
    for (const auto& [id, c] : r.channels()) {
        const Gaps& g = gaps[id];
        const double span = c.message_count > 1 ? ns_to_seconds(static_cast<Nanoseconds>(c.last_time - c.first_time)) : 0.0;
        Json s = {
            {"channel", c.topic},
            {"id", id},
            {"message_encoding", c.message_encoding},
            {"messages", c.message_count},
            {"first_s", c.message_count ? ns_to_seconds(static_cast<Nanoseconds>(c.first_time - start)) : 0.0},
            {"duration_s", span},
            {"rate_hz", span > 0 ? static_cast<double>(c.message_count - 1) / span : 0.0},
            {"gaps", {{"sequence_gaps", g.sequence_gaps}, {"missing", g.missing}, {"max_interval_ms", static_cast<double>(g.max_interval) * 1e-6}}}};
        for (const char* key : {"device", "stream", "kind", "unit"})
            if (auto it = c.metadata.find(key); it != c.metadata.end()) s[key] = it->second;
        if (auto it = c.metadata.find("rate_hz"); it != c.metadata.end()) s["nominal_rate_hz"] = std::strtod(it->second.c_str(), nullptr);
        if (c.topic == step_log_topic) s["kind"] = "step-log";  // not a device's stream: a live session's steps
        info["streams"].push_back(s);
    }
    if (const auto log = StepLog::read(r))
        info["step_log"] = {{"steps", log->steps()}, {"session_s", ns_to_seconds(log->covered_until())}, {"undecodable", log->undecodable()}};
    info["damage"] = Json::array();
    for (const McapDamage& d : r.damage()) info["damage"].push_back({{"offset", d.offset}, {"what", d.what}});
    return info;
}

std::string recording_info_text(const Json& info) {
    std::string out;
    char line[512];
    std::snprintf(line, sizeof line, "%s: %.1f MB, %s, %llu messages over %.2f s, %s\n", info["file"].get<std::string>().c_str(),
                  static_cast<double>(info["size_bytes"].get<std::uint64_t>()) / 1e6, info["library"].get<std::string>().c_str(),
                  static_cast<unsigned long long>(info["messages"].get<std::uint64_t>()), info["duration_s"].get<double>(),
                  info["intact"].get<bool>() ? "intact" : "DAMAGED");
    out += line;
    for (const auto& [name, values] : info["metadata"].items()) {
        out += "  metadata " + name + ":";
        for (const auto& [k, v] : values.items()) out += " " + k + "=" + v.get<std::string>();
        out += "\n";
    }
    for (const auto& a : info["attachments"]) {
        std::snprintf(line, sizeof line, "  attachment %s (%s, %llu bytes)\n", a["name"].get<std::string>().c_str(),
                      a["media_type"].get<std::string>().c_str(), static_cast<unsigned long long>(a["size_bytes"].get<std::uint64_t>()));
        out += line;
    }
    std::snprintf(line, sizeof line, "  %-28s %-12s %9s %9s %9s %7s %9s\n", "stream", "kind", "messages", "rate Hz", "duration", "gaps", "max gap");
    out += line;
    for (const auto& s : info["streams"]) {
        std::snprintf(line, sizeof line, "  %-28s %-12s %9llu %9.2f %8.2fs %7llu %7.1fms\n", s["channel"].get<std::string>().c_str(),
                      // Not a device's stream (a Foxglove channel beside them): its message encoding.
                      s.value("kind", s.value("message_encoding", std::string("?"))).c_str(),
                      static_cast<unsigned long long>(s["messages"].get<std::uint64_t>()), s["rate_hz"].get<double>(), s["duration_s"].get<double>(),
                      static_cast<unsigned long long>(s["gaps"]["sequence_gaps"].get<std::uint64_t>()), s["gaps"]["max_interval_ms"].get<double>());
        out += line;
    }
    for (const auto& d : info["damage"]) {
        std::snprintf(line, sizeof line, "  damage at offset %llu: %s\n", static_cast<unsigned long long>(d["offset"].get<std::uint64_t>()),
                      d["what"].get<std::string>().c_str());
        out += line;
    }
    return out;
}

int recording_exit_status(const McapReader& r) {
    if (r.intact()) return 0;
    return r.message_count() > 0 ? 2 : 1;
}

}  // namespace cave
