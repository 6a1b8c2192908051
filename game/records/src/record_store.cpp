#include "cave/records/record_store.hpp"

#include <chrono>
#include <cstdlib>
#include <thread>

namespace cave {

namespace {

constexpr const char* columns =
    "id, trainee, scenario, scenario_title, started_at, duration_s, outcome, reason, score, pass_mark, passed, pull_s, aim_s, squeeze_s, "
    "sweep_s, time_to_extinguish_s, agent_used_kg, state_hash, source, recording, recording_sha256, report";

// A row as the store holds it (its text valid UTF-8: SqliteStatement::text).
TrainingRecord read_row(const SqliteStatement& s) {
    TrainingRecord t;
    int c = 0;
    t.id = s.text(c++);
    t.trainee = s.text(c++);
    t.scenario = s.text(c++);
    t.scenario_title = s.text(c++);
    t.started_at = s.text(c++);
    t.duration_s = s.real(c++);
    t.outcome = s.text(c++);
    t.reason = s.text(c++);
    t.score = static_cast<int>(s.integer(c++));
    t.pass_mark = static_cast<int>(s.integer(c++));
    t.passed = s.integer(c++) != 0;
    t.pull_s = s.optional_real(c++);
    t.aim_s = s.optional_real(c++);
    t.squeeze_s = s.optional_real(c++);
    t.sweep_s = s.optional_real(c++);
    t.time_to_extinguish_s = s.optional_real(c++);
    t.agent_used_kg = s.real(c++);
    t.state_hash = s.text(c++);
    t.source = s.text(c++);
    t.recording = s.text(c++);
    t.recording_sha256 = s.text(c++);
    t.report = s.text(c++);
    return t;
}

// The schema version a database claims: one this program can migrate from, or an error.
// Migrations are indexed by it, so a negative one (a hand edit, another program's file)
// is refused like a newer one.
void check_version(const SqliteDatabase& db, std::int64_t have, std::int64_t latest) {
    if (have < 0)
        throw RecordsError(db.file().string() + ": the records database claims schema version " + std::to_string(have) +
                           ", which no cave writes; it is left as it is");
    if (have > latest)
        throw RecordsError(db.file().string() + ": the records database is version " + std::to_string(have) +
                           ", made by a newer cave (this one knows " + std::to_string(latest) + "); it is left as it is");
}

// One migration per transaction, the version read inside it: two sessions opening a new
// database at once migrate it once (the second waits for the first, then finds it done).
void migrate(SqliteDatabase& db, const std::vector<RecordsMigration>& migrations) {
    const auto latest = static_cast<std::int64_t>(migrations.size());
    for (;;) {
        SqliteTransaction t(db);
        const std::int64_t have = db.user_version();
        check_version(db, have, latest);
        if (have == latest) return;  // the transaction ends unchanged
        migrations[static_cast<std::size_t>(have)].apply(db);
        db.exec("PRAGMA user_version = " + std::to_string(have + 1));
        t.commit();
    }
}

std::string csv_field(const std::string& text) {
    if (text.find_first_of(",\"\r\n") == std::string::npos) return text;
    std::string out = "\"";
    for (const char ch : text) {
        if (ch == '"') out += '"';
        out += ch;
    }
    return out + "\"";
}

std::string number(double v) {
    char text[32];
    std::snprintf(text, sizeof text, "%.3f", v);
    return text;
}
std::string number(const std::optional<double>& v) { return v ? number(*v) : std::string(); }

// The file a store opens: a writer's folder made, a reader's database there already.
const std::filesystem::path& prepared_path(const std::filesystem::path& file, RecordStore::Access access) {
    if (access == RecordStore::Access::write && !file.parent_path().empty()) {
        std::error_code ec;
        std::filesystem::create_directories(file.parent_path(), ec);  // when it fails, opening says why
    }
    if (access == RecordStore::Access::read && !std::filesystem::exists(file))
        throw RecordsError(file.string() + ": no records database (a finished scenario session makes one)");
    return file;
}

}  // namespace

const std::vector<RecordsMigration>& records_migrations() {
    static const std::vector<RecordsMigration> all = {
        {"version 1: the sessions table",
         [](SqliteDatabase& db) {
             db.exec(R"(CREATE TABLE sessions (
                 id TEXT PRIMARY KEY,
                 trainee TEXT NOT NULL,
                 scenario TEXT NOT NULL,
                 scenario_title TEXT NOT NULL,
                 started_at TEXT NOT NULL,
                 duration_s REAL NOT NULL,
                 outcome TEXT NOT NULL,
                 reason TEXT NOT NULL,
                 score INTEGER NOT NULL,
                 pass_mark INTEGER NOT NULL,
                 passed INTEGER NOT NULL,
                 pull_s REAL, aim_s REAL, squeeze_s REAL, sweep_s REAL,
                 time_to_extinguish_s REAL,
                 agent_used_kg REAL NOT NULL,
                 state_hash TEXT NOT NULL,
                 source TEXT NOT NULL,
                 recording TEXT NOT NULL,
                 recording_sha256 TEXT NOT NULL,
                 report TEXT NOT NULL))");
         }},
        {"version 2: sessions by trainee and time",
         [](SqliteDatabase& db) { db.exec("CREATE INDEX sessions_by_trainee ON sessions (trainee, started_at)"); }},
    };
    return all;
}

RecordStore::RecordStore(const std::filesystem::path& file, Access access, const std::vector<RecordsMigration>& migrations)
    : db_(prepared_path(file, access), access == Access::write ? SqliteDatabase::Mode::read_write_create : SqliteDatabase::Mode::read_only) {
    if (access == Access::write) {
        if (db_.read_only()) throw RecordsError(file.string() + ": the records database is read-only: no record can be added");
        // WAL: readers go on while a session writes; FULL: a committed record survives a crash.
        // Sessions ending at once may open a new database together: switching it to WAL can
        // come back busy without SQLite's busy wait (the switch needs the file alone), so
        // that part is tried again for a few seconds before it is an error.
        for (int attempt = 0;; ++attempt) {
            try {
                db_.exec("PRAGMA journal_mode = WAL");
                db_.exec("PRAGMA synchronous = FULL");
                migrate(db_, migrations);
                break;
            } catch (const RecordsError& e) {
                const std::string what = e.what();
                const bool busy = what.find("locked") != std::string::npos || what.find("busy") != std::string::npos;
                if (!busy || attempt >= 100) throw;
                std::this_thread::sleep_for(std::chrono::milliseconds(10 + 5 * (attempt % 8)));
            }
        }
    } else {
        const auto latest = static_cast<std::int64_t>(migrations.size());
        const std::int64_t have = db_.user_version();
        check_version(db_, have, latest);
        if (have < latest) {
            // An older program's database: brought up to date by a writer of its own (which
            // says so clearly when the file cannot be written), then read as usual.
            SqliteDatabase writer(file, SqliteDatabase::Mode::read_write);
            writer.exec("PRAGMA journal_mode = WAL");
            migrate(writer, migrations);
        }
    }
}

std::filesystem::path RecordStore::default_path() {
    if (const char* xdg = std::getenv("XDG_DATA_HOME"); xdg && *xdg) return std::filesystem::path(xdg) / "cave" / "records.sqlite";
    const char* home = std::getenv("HOME");
    return std::filesystem::path(home && *home ? home : ".") / ".local" / "share" / "cave" / "records.sqlite";
}

void RecordStore::add(const TrainingRecord& t) {
    SqliteTransaction transaction(db_);
    SqliteStatement s = db_.prepare(std::string("INSERT INTO sessions (") + columns +
                                    ") VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12, ?13, ?14, ?15, ?16, ?17, ?18, ?19, ?20, ?21, ?22)");
    s.bind(1, t.id).bind(2, t.trainee).bind(3, t.scenario).bind(4, t.scenario_title).bind(5, t.started_at).bind(6, t.duration_s);
    s.bind(7, t.outcome).bind(8, t.reason).bind(9, std::int64_t{t.score}).bind(10, std::int64_t{t.pass_mark}).bind(11, std::int64_t{t.passed});
    s.bind(12, t.pull_s).bind(13, t.aim_s).bind(14, t.squeeze_s).bind(15, t.sweep_s).bind(16, t.time_to_extinguish_s);
    s.bind(17, t.agent_used_kg).bind(18, t.state_hash).bind(19, t.source).bind(20, t.recording).bind(21, t.recording_sha256).bind(22, t.report);
    s.run();
    transaction.commit();
}

std::vector<TrainingRecord> RecordStore::list(const RecordFilter& f) {
    SqliteStatement s = db_.prepare(std::string("SELECT ") + columns +
                                    " FROM sessions WHERE (?1 IS NULL OR trainee = ?1) AND (?2 IS NULL OR scenario = ?2)"
                                    " AND (?3 IS NULL OR started_at >= ?3) ORDER BY started_at, rowid");
    if (f.trainee) s.bind(1, *f.trainee);
    if (f.scenario) s.bind(2, *f.scenario);
    if (f.since) s.bind(3, *f.since);
    std::vector<TrainingRecord> out;
    while (s.step()) out.push_back(read_row(s));
    return out;
}

std::optional<TrainingRecord> RecordStore::find(const std::string& id, bool* ambiguous) {
    if (ambiguous) *ambiguous = false;
    // A prefix as given, its LIKE wildcards taken literally.
    std::string pattern;
    for (const char ch : id) {
        if (ch == '%' || ch == '_' || ch == '\\') pattern += '\\';
        pattern += ch;
    }
    SqliteStatement s = db_.prepare(std::string("SELECT ") + columns + " FROM sessions WHERE id LIKE ?1 ESCAPE '\\' LIMIT 2");
    s.bind(1, pattern + "%");
    if (!s.step()) return std::nullopt;
    TrainingRecord first = read_row(s);
    if (first.id != id && s.step()) {
        if (ambiguous) *ambiguous = true;
        return std::nullopt;
    }
    return first;
}

std::string records_csv(const std::vector<TrainingRecord>& records) {
    std::string out =
        "id,trainee,scenario,started_at,duration_s,outcome,reason,score,pass_mark,passed,pull_s,aim_s,squeeze_s,sweep_s,time_to_extinguish_s,"
        "agent_used_kg,state_hash,source,recording,recording_sha256,report\r\n";
    for (const TrainingRecord& t : records) {
        const std::string fields[] = {t.id,
                                      t.trainee,
                                      t.scenario,
                                      t.started_at,
                                      number(t.duration_s),
                                      t.outcome,
                                      t.reason,
                                      std::to_string(t.score),
                                      std::to_string(t.pass_mark),
                                      t.passed ? "true" : "false",
                                      number(t.pull_s),
                                      number(t.aim_s),
                                      number(t.squeeze_s),
                                      number(t.sweep_s),
                                      number(t.time_to_extinguish_s),
                                      number(t.agent_used_kg),
                                      t.state_hash,
                                      t.source,
                                      t.recording,
                                      t.recording_sha256,
                                      t.report};
        std::string line;
        for (const std::string& f : fields) line += (line.empty() ? "" : ",") + csv_field(f);
        out += line + "\r\n";
    }
    return out;
}

}  // namespace cave
