#pragma once
// A finished scenario session's training record (game/records): which runs add one -- a
// live or scripted (--bot) session by default, a replay only with --records FILE, none with
// --no-records or on a render node --, and the record made from the session's report, its
// recording (path and SHA-256) and the time it started.
#include <chrono>
#include <filesystem>
#include <optional>
#include <string>

#include "cave/core/config.hpp"
#include "cave/run/run_options.hpp"

namespace cave {

struct RunPlan;

struct RecordsPlan {
    std::filesystem::path file;  // the database
    std::string source;  // live, bot, replay or none (a scenario run with no input)
};

// Whether and where this run adds a record (none for a scene, or as said above).
std::optional<RecordsPlan> plan_records(const RunOptions& options, const RunPlan& plan);

struct AddedRecord {
    std::string id;  // the new record's session id; empty when it could not be added
    std::string error;  // why not ("" when added): the database's file and SQLite's message
};

// Adds the session's record; never throws (a database that cannot take it is an error to
// report, while the session's own files are already written).
AddedRecord add_training_record(const RunPlan& plan, const Json& report, std::chrono::system_clock::time_point started_at,
                                const std::filesystem::path& report_html);

}  // namespace cave
