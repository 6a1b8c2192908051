#include "cave/records/xapi.hpp"

#include <cmath>
#include <cstdio>
#include <ctime>

#include "cave/core/sha256.hpp"

namespace cave {

namespace {

constexpr const char* adl_verbs = "http://adlnet.gov/expapi/verbs/";

// A name-based UUID (RFC 4122 layout, version 8 "custom": SHA-256 of the session id and
// the verb), so the same records always export the same statement ids.
std::string statement_id(const std::string& session, const std::string& verb) {
    Sha256 h;
    h.update(session + "/" + verb);
    return uuid_text(h.digest().data(), 8);
}

// started_at + the session's duration, as ISO 8601 UTC (the record's times are UTC).
std::string end_time(const TrainingRecord& r) {
    std::tm t{};
    if (!strptime(r.started_at.c_str(), "%Y-%m-%dT%H:%M:%SZ", &t)) return r.started_at;
    const std::time_t start = timegm(&t);
    // A hand-edited or foreign row may hold any duration or year: the end is computed only
    // where the clock can hold it (its nanoseconds reach 2262), else the start is given
    // (found by the records fuzz target: a year 9553 overflowed from_time_t).
    constexpr double latest = 9.0e9;  // seconds since 1970: the year 2255
    const double end = static_cast<double>(start) + (std::isfinite(r.duration_s) && r.duration_s > 0 ? r.duration_s : 0.0);
    if (start < 0 || end > latest) return r.started_at;
    return iso8601_utc(std::chrono::system_clock::from_time_t(static_cast<std::time_t>(std::llround(end))));
}

Json verb(const std::string& name) { return {{"id", std::string(adl_verbs) + name}, {"display", {{"en-US", name}}}}; }

std::string scenario_iri(const XapiSettings& s, const std::string& scenario) {
    std::string id;
    for (const char ch : scenario) id += (std::isalnum(static_cast<unsigned char>(ch)) || ch == '-' || ch == '_') ? ch : '-';
    return s.activity_base + "/scenarios/" + id;
}

void check_iri(const ConfigNode& n, const char* key) {
    if (!n.has(key)) return;
    const std::string v = n[key].as_string();
    if (v.rfind("https://", 0) != 0 && v.rfind("http://", 0) != 0) n[key].fail("expected an absolute http(s) IRI");
    if (v.find_first_of(" \t\r\n<>\"{}|\\^`") != std::string::npos) n[key].fail("expected an IRI without spaces or <>\"{}|\\^`");
}

}  // namespace

XapiSettings load_xapi_settings(const std::filesystem::path& file) {
    XapiSettings s;
    if (!std::filesystem::exists(file)) return s;
    const JsonDocument doc = load_json_file(file);
    const ConfigNode root(doc);
    root.expect_only({"description", "home_page", "activity_base"});
    check_iri(root, "home_page");
    check_iri(root, "activity_base");
    s.home_page = root.get_or<std::string>("home_page", s.home_page);
    s.activity_base = root.get_or<std::string>("activity_base", s.activity_base);
    while (!s.activity_base.empty() && s.activity_base.back() == '/') s.activity_base.pop_back();
    return s;
}

Json xapi_statements(const std::vector<TrainingRecord>& records, const XapiSettings& settings) {
    Json all = Json::array();
    const std::string ext = settings.activity_base + "/extensions/";
    for (const TrainingRecord& r : records) {
        const Json actor = {{"objectType", "Agent"}, {"account", {{"homePage", settings.home_page}, {"name", r.trainee}}}};
        const Json object = {{"objectType", "Activity"},
                             {"id", scenario_iri(settings, r.scenario)},
                             {"definition",
                              {{"name", {{"en-US", r.scenario_title.empty() ? r.scenario : r.scenario_title}}},
                               {"description", {{"en-US", "CAVE fire-fighting training scenario '" + r.scenario + "'"}}},
                               {"type", "http://adlnet.gov/expapi/activities/simulation"}}}};
        Json extensions = {{ext + "state-hash", r.state_hash}, {ext + "outcome", r.outcome}};
        const std::pair<const char*, const std::optional<double>*> steps[] = {
            {"pass-pull-s", &r.pull_s}, {"pass-aim-s", &r.aim_s}, {"pass-squeeze-s", &r.squeeze_s}, {"pass-sweep-s", &r.sweep_s}};
        for (const auto& [name, value] : steps)
            if (*value) extensions[ext + name] = **value;  // a step not done: no extension
        const Json context = {{"registration", r.id}, {"platform", "cave"}, {"extensions", extensions}};
        const Json score = {{"scaled", static_cast<double>(r.score) / 100.0}, {"raw", r.score}, {"min", 0}, {"max", 100}};
        const std::string ended = end_time(r);
        const auto statement = [&](const std::string& name, const std::string& timestamp, bool with_result) {
            Json s = {{"id", statement_id(r.id, name)}, {"actor", actor}, {"verb", verb(name)}, {"object", object}, {"context", context},
                      {"timestamp", timestamp}};
            if (with_result)
                s["result"] = {{"score", score}, {"success", r.passed}, {"completion", true}, {"duration", iso8601_duration(r.duration_s)}};
            return s;
        };
        all.push_back(statement("attempted", r.started_at, false));
        all.push_back(statement(r.passed ? "passed" : "failed", ended, true));
        all.push_back(statement("completed", ended, true));
    }
    return all;
}

}  // namespace cave
