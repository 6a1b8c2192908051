#pragma once
// The training records as xAPI 1.0.3 statements (https://github.com/adlnet/xAPI-Spec), for
// a learning record store: per session, "attempted" (at its start), then "passed" or
// "failed" (by the scenario's pass mark) and "completed" (at its end), each with a
// timestamp. The actor is an Agent known by an account -- the site's homePage and the
// trainee's pseudonym, never a real name; the object is an Activity per scenario; the
// result carries the score, success, completion and duration; the PASS times and the
// state hash go in context.extensions under IRIs of the project's.
#include <string>
#include <vector>

#include "cave/core/config.hpp"
#include "cave/records/training_record.hpp"

namespace cave {

struct XapiSettings {
    std::string home_page = "https://cave-training.example";  // the account's homePage: the training site
    std::string activity_base = "https://cave-training.example/xapi";  // activities and extensions live under it
};

// content/records/xapi.json ({"home_page", "activity_base"}), the defaults without one;
// ConfigError names the file and field for a bad one (not an absolute http(s) IRI).
XapiSettings load_xapi_settings(const std::filesystem::path& file);

// Every record's statements, in order, as one JSON array. Deterministic: a statement's id
// is derived from the session's id and its verb.
Json xapi_statements(const std::vector<TrainingRecord>& records, const XapiSettings& settings);

}  // namespace cave
