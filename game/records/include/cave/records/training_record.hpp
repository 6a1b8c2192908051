#pragma once
// One finished training session as the records keep it: who (a pseudonym, never a real
// name), which scenario, when, how it ended, the score and the PASS times, and the files
// it left (the recording with its SHA-256, the report).
#include <chrono>
#include <cstdint>
#include <optional>
#include <string>

#include "cave/core/config.hpp"

namespace cave {

struct TrainingRecord {
    std::string id;  // RFC 4122 version 4 UUID
    std::string trainee = "anonymous";
    std::string scenario, scenario_title;
    std::string started_at;  // UTC, ISO 8601: 2026-12-23T20:11:42Z
    double duration_s = 0;  // the scenario's clock
    std::string outcome, reason;
    int score = 0, pass_mark = 70;
    bool passed = false;  // the goal reached with the pass mark or more
    std::optional<double> pull_s, aim_s, squeeze_s, sweep_s;  // the PASS steps, none when not done
    std::optional<double> time_to_extinguish_s;
    double agent_used_kg = 0;
    std::string state_hash;
    std::string source;  // live, bot or replay
    std::string recording, recording_sha256;  // empty when the session was not recorded
    std::string report;  // report.html
};

// A record from a session's report.json (the keys training_report.hpp fixes); id,
// started_at, source and the files are the caller's. Throws ConfigError for a report
// without its keys.
TrainingRecord record_from_report(const Json& report);

Json to_json(const TrainingRecord& record);

// A fresh random (version 4) UUID, from the system's random device.
std::string new_uuid();
// 16 bytes as a UUID's text (8-4-4-4-12 hex digits), its version nibble set to `version`
// and its variant to RFC 4122's.
std::string uuid_text(const std::uint8_t* bytes, unsigned version);
// "2026-12-23T20:11:42Z"
std::string iso8601_utc(std::chrono::system_clock::time_point t);
// "PT41.01S": a duration as ISO 8601 (xAPI's result.duration).
std::string iso8601_duration(double seconds);

}  // namespace cave
