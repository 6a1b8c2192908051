#include "cave/records/training_record.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <random>

namespace cave {

namespace {

std::optional<double> seconds(const Json& j) { return j.is_number() ? std::optional<double>(j.get<double>()) : std::nullopt; }
Json or_null(const std::optional<double>& v) { return v ? Json(*v) : Json(nullptr); }

}  // namespace

TrainingRecord record_from_report(const Json& report) {
    const JsonDocument doc{"report.json", report};
    const ConfigNode r(doc);
    TrainingRecord t;
    t.scenario = r.get<std::string>("scenario");
    t.scenario_title = r.get_or<std::string>("title", t.scenario);
    t.outcome = r.get<std::string>("outcome");
    t.reason = r.get_or<std::string>("reason", "");
    t.duration_s = r.get<double>("duration_s");
    t.score = r.get<int>("score");
    t.pass_mark = r.get_or<int>("pass_mark", t.pass_mark);
    t.passed = r.get_or<bool>("passed", false);
    const Json& pass = r["pass"].json();
    t.pull_s = seconds(pass.value("pull", Json()));
    t.aim_s = seconds(pass.value("aim", Json()));
    t.squeeze_s = seconds(pass.value("squeeze", Json()));
    t.sweep_s = seconds(pass.value("sweep", Json()));
    t.time_to_extinguish_s = seconds(report.value("time_to_extinguish_s", Json()));
    t.agent_used_kg = r.get_or<double>("agent_used_kg", 0.0);
    t.state_hash = r.get_or<std::string>("state_hash", "");
    const std::string trainee = r.get_or<std::string>("trainee", "");
    if (!trainee.empty()) t.trainee = trainee;
    return t;
}

Json to_json(const TrainingRecord& t) {
    return {{"id", t.id},
            {"trainee", t.trainee},
            {"scenario", t.scenario},
            {"scenario_title", t.scenario_title},
            {"started_at", t.started_at},
            {"duration_s", t.duration_s},
            {"outcome", t.outcome},
            {"reason", t.reason},
            {"score", t.score},
            {"pass_mark", t.pass_mark},
            {"passed", t.passed},
            {"pass", {{"pull", or_null(t.pull_s)}, {"aim", or_null(t.aim_s)}, {"squeeze", or_null(t.squeeze_s)}, {"sweep", or_null(t.sweep_s)}}},
            {"time_to_extinguish_s", or_null(t.time_to_extinguish_s)},
            {"agent_used_kg", t.agent_used_kg},
            {"state_hash", t.state_hash},
            {"source", t.source},
            {"recording", t.recording.empty() ? Json(nullptr) : Json(t.recording)},
            {"recording_sha256", t.recording_sha256.empty() ? Json(nullptr) : Json(t.recording_sha256)},
            {"report", t.report}};
}

std::string uuid_text(const std::uint8_t* bytes, unsigned version) {
    std::uint8_t b[16];
    std::copy(bytes, bytes + 16, b);
    b[6] = static_cast<std::uint8_t>((b[6] & 0x0f) | (version << 4));
    b[8] = static_cast<std::uint8_t>((b[8] & 0x3f) | 0x80);  // the RFC 4122 variant
    char text[37];
    std::snprintf(text, sizeof text, "%02x%02x%02x%02x-%02x%02x-%02x%02x-%02x%02x-%02x%02x%02x%02x%02x%02x", b[0], b[1], b[2], b[3], b[4], b[5], b[6],
                  b[7], b[8], b[9], b[10], b[11], b[12], b[13], b[14], b[15]);
    return text;
}

std::string new_uuid() {
    std::random_device device;  // /dev/urandom on Linux
    std::uint8_t b[16];
    for (int i = 0; i < 16; i += 4) {
        const std::uint32_t r = device();
        for (int j = 0; j < 4; ++j) b[i + j] = static_cast<std::uint8_t>(r >> (8 * j));
    }
    return uuid_text(b, 4);
}

std::string iso8601_utc(std::chrono::system_clock::time_point t) {
    const std::time_t seconds = std::chrono::system_clock::to_time_t(t);
    std::tm utc{};
    gmtime_r(&seconds, &utc);
    char text[32];
    std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &utc);
    return text;
}

std::string iso8601_duration(double seconds) {
    char text[48];
    std::snprintf(text, sizeof text, "PT%.2fS", std::max(0.0, std::round(seconds * 100.0) / 100.0));
    return text;
}

}  // namespace cave
