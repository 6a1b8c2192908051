// `cave records`: the instructor's history of trainees -- the finished scenario sessions in
// the training records (game/records), listed and filtered, one shown, or exported as CSV
// or xAPI 1.0.3 statements for a learning record store. Reads only; a session adds records.
#include <cstdio>
#include <fstream>
#include <iostream>

#include "cave/options/args.hpp"
#include "cave/options/content_paths.hpp"
#include "cave/records/record_store.hpp"
#include "cave/records/xapi.hpp"
#include "commands.hpp"

namespace cave {

namespace {

constexpr const char* usage = R"(usage: cave records list [--trainee P] [--scenario S] [--since DATE] [--json] [--records FILE]
       cave records show ID [--json] [--records FILE]
       cave records export (--csv FILE | --xapi FILE) [--trainee P] [--scenario S] [--since DATE]
                           [--xapi-config FILE] [--records FILE]

The training records: every finished scenario session (live, --bot, or a replay run with
--records) as cave run added it, oldest first.

  list     the sessions, one a line (with --json: {"sessions": [...]}), filtered by
           trainee pseudonym, scenario, or start (--since 2026-12-01, or a UTC time
           2026-12-01T14:00:00Z: sessions started then or later)
  show     one session, by its id or a prefix of it that no other id has
  export   the sessions (filtered as for list) as CSV (RFC 4180) or as one JSON array of
           xAPI 1.0.3 statements: per session attempted, passed or failed (by the
           scenario's pass mark), completed. The actor is an account on the site's
           homePage named by the pseudonym; --xapi-config FILE (default
           <content>/records/xapi.json) sets the homePage and the activity IRIs

  --records FILE   the database (default $XDG_DATA_HOME/cave/records.sqlite, else
                   ~/.local/share/cave/records.sqlite)
  --content DIR    the content folder (for the default --xapi-config)
)";

const cli::OptionSpec spec{{"trainee", "scenario", "since", "records", "csv", "xapi", "xapi-config", "content"}, {"help", "json"}, 2};

// YYYY-MM-DD or YYYY-MM-DDTHH:MM:SSZ, as the records store their starts (UTC).
std::string parse_since(const std::string& text) {
    int y = 0, mo = 0, d = 0, h = 0, mi = 0, s = 0;
    char tail = 0;
    const bool date = text.size() == 10 && std::sscanf(text.c_str(), "%4d-%2d-%2d%c", &y, &mo, &d, &tail) == 3;
    const bool time = text.size() == 20 && std::sscanf(text.c_str(), "%4d-%2d-%2dT%2d:%2d:%2dZ", &y, &mo, &d, &h, &mi, &s) == 6;
    if ((!date && !time) || mo < 1 || mo > 12 || d < 1 || d > 31 || h > 23 || mi > 59 || s > 60)
        throw cli::UsageError("--since expects a date (2026-12-01) or a UTC time (2026-12-01T14:00:00Z), got '" + text + "'");
    return text;
}

RecordFilter filter_of(const cli::Args& args) {
    RecordFilter f;
    f.trainee = args.value("trainee");
    f.scenario = args.value("scenario");
    if (auto since = args.value("since")) f.since = parse_since(*since);
    return f;
}

std::filesystem::path database(const cli::Args& args) {
    const auto file = args.value("records");
    return file ? std::filesystem::path(*file) : RecordStore::default_path();
}

std::string seconds_or_dash(const std::optional<double>& v) {
    if (!v) return "-";
    char text[16];
    std::snprintf(text, sizeof text, "%.1f", *v);
    return text;
}

void print_line(const TrainingRecord& t) {
    char line[256];
    std::snprintf(line, sizeof line, "%.8s  %s  %-16s %-12s %-16s %3d %-4s %5.1f s  PASS %s/%s/%s/%s\n", t.id.c_str(), t.started_at.c_str(),
                  t.trainee.c_str(), t.scenario.c_str(), t.outcome.c_str(), t.score, t.passed ? "pass" : "fail", t.duration_s,
                  seconds_or_dash(t.pull_s).c_str(), seconds_or_dash(t.aim_s).c_str(), seconds_or_dash(t.squeeze_s).c_str(),
                  seconds_or_dash(t.sweep_s).c_str());
    std::cout << line;
}

int list(const cli::Args& args) {
    const RecordFilter filter = filter_of(args);  // a usage error before the database is opened
    RecordStore store(database(args), RecordStore::Access::read);
    const std::vector<TrainingRecord> records = store.list(filter);
    if (args.flag("json")) {
        Json sessions = Json::array();
        for (const TrainingRecord& t : records) sessions.push_back(to_json(t));
        std::cout << Json{{"sessions", sessions}}.dump(2) << "\n";
        return 0;
    }
    if (records.empty()) {
        std::cout << "no sessions in " << store.file().string()
                  << (args.value("trainee") || args.value("scenario") || args.value("since") ? " match" : "") << "\n";
        return 0;
    }
    std::cout
        << "id        started (UTC)         trainee          scenario     outcome          score     length   PASS pull/aim/squeeze/sweep (s)\n";
    for (const TrainingRecord& t : records) print_line(t);
    return 0;
}

int show(const cli::Args& args) {
    if (args.positional().size() != 2) throw cli::UsageError("records show takes one session id (or a prefix of one)");
    const std::string& id = args.positional()[1];
    RecordStore store(database(args), RecordStore::Access::read);
    bool ambiguous = false;
    const auto t = store.find(id, &ambiguous);
    if (!t) {
        std::cerr << "cave records: " << (ambiguous ? "more than one session's id starts with '" : "no session '") << id << "'"
                  << (ambiguous ? ": give more of it" : "") << " in " << store.file().string() << "\n";
        return 1;
    }
    if (args.flag("json")) {
        std::cout << to_json(*t).dump(2) << "\n";
        return 0;
    }
    std::cout << "session " << t->id << "\n  trainee    " << t->trainee << "\n  scenario   " << t->scenario << " (" << t->scenario_title << ")"
              << "\n  started    " << t->started_at << ", " << t->duration_s << " s\n  outcome    " << t->outcome << " (" << t->reason << ")"
              << "\n  score      " << t->score << "/100, pass mark " << t->pass_mark << ": " << (t->passed ? "passed" : "failed")
              << "\n  PASS (s)   pull " << seconds_or_dash(t->pull_s) << ", aim " << seconds_or_dash(t->aim_s) << ", squeeze "
              << seconds_or_dash(t->squeeze_s) << ", sweep " << seconds_or_dash(t->sweep_s) << "\n  fire out   "
              << seconds_or_dash(t->time_to_extinguish_s) << " s\n  agent used " << t->agent_used_kg << " kg\n  state hash " << t->state_hash
              << "\n  source     " << t->source << "\n  recording  "
              << (t->recording.empty() ? "(none)" : t->recording + " (SHA-256 " + t->recording_sha256 + ")") << "\n  report     " << t->report
              << "\n";
    return 0;
}

void write_file(const std::string& path, const std::string& text) {
    std::ofstream out(path, std::ios::binary);
    if (!out || !(out << text) || !out.flush()) throw std::runtime_error("cannot write " + path);
}

int export_records(const cli::Args& args) {
    const auto csv = args.value("csv"), xapi = args.value("xapi");
    if (!csv == !xapi) throw cli::UsageError("records export writes --csv FILE or --xapi FILE (one of them)");
    const RecordFilter filter = filter_of(args);
    RecordStore store(database(args), RecordStore::Access::read);
    const std::vector<TrainingRecord> records = store.list(filter);
    if (csv) {
        write_file(*csv, records_csv(records));
        std::cout << "cave records: " << records.size() << " sessions to " << *csv << "\n";
    } else {
        const std::filesystem::path config = args.value("xapi-config") ? std::filesystem::path(*args.value("xapi-config"))
                                                                       : find_content_dir(args.value("content")) / "records" / "xapi.json";
        if (args.value("xapi-config") && !std::filesystem::exists(config)) throw cli::UsageError("--xapi-config: no file " + config.string());
        const Json statements = xapi_statements(records, load_xapi_settings(config));
        write_file(*xapi, statements.dump(2) + "\n");
        std::cout << "cave records: " << statements.size() << " xAPI statements (" << records.size() << " sessions) to " << *xapi << "\n";
    }
    return 0;
}

}  // namespace

int cmd_records(const std::vector<std::string>& argv) {
    const cli::Args args(argv, spec);
    if (args.flag("help")) {
        std::cout << usage;
        return 0;
    }
    if (args.positional().empty()) throw cli::UsageError("records needs what to do: list, show ID or export");
    const std::string& what = args.positional()[0];
    if (what != "show" && args.positional().size() > 1)
        throw cli::UsageError("records " + what + " takes no argument '" + args.positional()[1] + "'");
    if (what != "export" && (args.value("csv") || args.value("xapi") || args.value("xapi-config")))
        throw cli::UsageError("--csv, --xapi and --xapi-config are for records export");
    if (what == "list") return list(args);
    if (what == "show") return show(args);
    if (what == "export") return export_records(args);
    throw cli::UsageError("records: unknown '" + what + "' (list, show ID or export)");
}

}  // namespace cave
