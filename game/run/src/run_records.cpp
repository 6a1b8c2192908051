#include "cave/run/run_records.hpp"

#include "cave/core/sha256.hpp"
#include "cave/records/record_store.hpp"
#include "cave/run/run_plan.hpp"

namespace cave {

namespace {

std::string input_source(const RunPlan& plan) {
    const SessionConfig& s = plan.session;
    if (std::holds_alternative<ReplayInput>(s.input)) return "replay";
    if (std::holds_alternative<LiveInput>(s.input) || std::holds_alternative<ResumeInput>(s.input)) return "live";
    if (plan.training && plan.training->bot) return "bot";
    return "none";
}

}  // namespace

std::optional<RecordsPlan> plan_records(const RunOptions& o, const RunPlan& plan) {
    if (!plan.training || plan.render_node || o.no_records) return std::nullopt;
    RecordsPlan r{o.records ? std::filesystem::path(*o.records) : RecordStore::default_path(), input_source(plan)};
    // A replay (or a scenario no one plays) is someone's session seen again: a record only when asked for.
    if (!o.records && r.source != "live" && r.source != "bot") return std::nullopt;
    return r;
}

AddedRecord add_training_record(const RunPlan& plan, const Json& report, std::chrono::system_clock::time_point started_at,
                                const std::filesystem::path& report_html) {
    AddedRecord added;
    try {
        TrainingRecord t = record_from_report(report);
        t.id = new_uuid();
        t.started_at = iso8601_utc(started_at);
        t.source = plan.records->source;
        const SessionConfig& s = plan.session;
        std::filesystem::path recording;
        if (s.record) recording = s.record->file;
        else if (plan.replay) recording = plan.replay->path();
        if (!recording.empty()) {
            t.recording = std::filesystem::absolute(recording).lexically_normal().string();
            t.recording_sha256 = sha256_file_hex(recording);
        }
        t.report = std::filesystem::absolute(report_html).lexically_normal().string();
        RecordStore(plan.records->file).add(t);
        added.id = t.id;
    } catch (const std::exception& e) {
        added.error = e.what();
    }
    return added;
}

}  // namespace cave
