// The training records on a real SQLite file: what a record keeps, lists and filters, the
// schema's migrations (and a newer program's database left alone), WAL readers beside a
// writer, a crash that loses no committed record, and the clear errors of a corrupt,
// read-only or locked database.
#include <gtest/gtest.h>
#include <grp.h>
#include <signal.h>
#include <sqlite3.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "cave/core/sha256.hpp"
#include "cave/records/record_store.hpp"

namespace cave {
namespace {

std::filesystem::path fresh_file(const std::string& name) {
    const auto dir = std::filesystem::path(CAVE_TEST_OUTPUT_DIR) / "records" / name;
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    return dir / "records.sqlite";
}

TrainingRecord sample(const std::string& trainee, const std::string& scenario, const std::string& started_at) {
    TrainingRecord t;
    t.id = new_uuid();
    t.trainee = trainee;
    t.scenario = scenario;
    t.scenario_title = "Kitchen fire";
    t.started_at = started_at;
    t.duration_s = 41.25;
    t.outcome = "extinguished";
    t.reason = "the fire is out";
    t.score = 82;
    t.passed = true;
    t.pull_s = 1.5;
    t.aim_s = 2.25;
    t.squeeze_s = 3.0;
    t.time_to_extinguish_s = 30.5;
    t.agent_used_kg = 4.75;
    t.state_hash = "0x38029f2b74af8b47";
    t.source = "bot";
    t.recording = "/tmp/session.mcap";
    t.recording_sha256 = std::string(64, 'a');
    t.report = "/tmp/out/report.html";
    return t;
}

std::string sql_text(const std::filesystem::path& file, const std::string& query) {
    SqliteDatabase db(file, SqliteDatabase::Mode::read_only);
    SqliteStatement s = db.prepare(query);
    return s.step() ? s.text(0) : std::string();
}

// Another row like the first, under a new id (inside the caller's transaction).
void insert_copy(SqliteDatabase& db, const std::string& id) {
    db.exec("CREATE TEMP TABLE IF NOT EXISTS copy AS SELECT * FROM sessions LIMIT 1; UPDATE copy SET id = '" + id +
            "'; INSERT INTO sessions SELECT * FROM copy; DROP TABLE copy");
}

std::string error_of(const std::function<void()>& f) {
    try {
        f();
    } catch (const RecordsError& e) {
        return e.what();
    }
    return "(no error)";
}

TEST(Records, ARecordKeepsEveryFieldAndAStepNotDoneStaysNull) {
    const auto file = fresh_file("round_trip");
    const TrainingRecord t = sample("trainee-17", "residential", "2026-12-23T20:11:42Z");
    RecordStore(file).add(t);
    RecordStore store(file, RecordStore::Access::read);
    const auto all = store.list();
    ASSERT_EQ(all.size(), 1u);
    EXPECT_EQ(to_json(all[0]), to_json(t));
    EXPECT_FALSE(all[0].sweep_s.has_value());
    EXPECT_TRUE(to_json(all[0])["pass"]["sweep"].is_null());
}

TEST(Records, ListFiltersByTraineeScenarioAndDateOldestFirst) {
    const auto file = fresh_file("filters");
    RecordStore store(file);
    store.add(sample("trainee-2", "industrial", "2026-12-22T09:00:00Z"));
    store.add(sample("trainee-1", "residential", "2026-12-23T10:00:00Z"));
    store.add(sample("trainee-1", "industrial", "2026-12-21T08:00:00Z"));
    const auto all = store.list();
    ASSERT_EQ(all.size(), 3u);
    EXPECT_EQ(all[0].started_at, "2026-12-21T08:00:00Z");
    EXPECT_EQ(all[2].started_at, "2026-12-23T10:00:00Z");
    EXPECT_EQ(store.list({.trainee = "trainee-1"}).size(), 2u);
    EXPECT_EQ(store.list({.trainee = "trainee-1", .scenario = "industrial"}).size(), 1u);
    EXPECT_EQ(store.list({.since = "2026-12-22"}).size(), 2u);
    EXPECT_EQ(store.list({.trainee = "nobody"}).size(), 0u);
    // A filter's text is a value, never SQL.
    EXPECT_EQ(store.list({.trainee = "x' OR '1'='1"}).size(), 0u);
}

TEST(Records, FindTakesAnIdOrAPrefixOnlyOneRecordHas) {
    const auto file = fresh_file("find");
    RecordStore store(file);
    TrainingRecord a = sample("a", "residential", "2026-12-23T10:00:00Z"), b = a;
    a.id = "aaaa1111-0000-4000-8000-000000000000";
    b.id = "aaaa2222-0000-4000-8000-000000000000";
    store.add(a);
    store.add(b);
    EXPECT_EQ(store.find(a.id)->id, a.id);
    EXPECT_EQ(store.find("aaaa2")->id, b.id);
    bool ambiguous = false;
    EXPECT_FALSE(store.find("aaaa", &ambiguous).has_value());
    EXPECT_TRUE(ambiguous);
    EXPECT_FALSE(store.find("bbbb", &ambiguous).has_value());
    EXPECT_FALSE(ambiguous);
    EXPECT_FALSE(store.find("%", &ambiguous).has_value());  // LIKE's wildcards are literal
    EXPECT_FALSE(ambiguous);
}

TEST(Records, TheDatabaseRunsInWalModeWithTheLatestSchema) {
    const auto file = fresh_file("wal");
    RecordStore store(file);
    EXPECT_EQ(sql_text(file, "PRAGMA journal_mode"), "wal");
    EXPECT_EQ(store.schema_version(), static_cast<std::int64_t>(records_migrations().size()));
}

TEST(Records, AnOlderDatabaseIsMigratedAndKeepsItsRecords) {
    const auto file = fresh_file("migrate");
    const std::vector<RecordsMigration> first_only(records_migrations().begin(), records_migrations().begin() + 1);
    const TrainingRecord t = sample("trainee-3", "evacuation", "2026-12-20T12:00:00Z");
    {
        RecordStore old(file, RecordStore::Access::write, first_only);
        EXPECT_EQ(old.schema_version(), 1);
        old.add(t);
    }
    EXPECT_EQ(sql_text(file, "SELECT name FROM sqlite_master WHERE name = 'sessions_by_trainee'"), "");
    RecordStore store(file, RecordStore::Access::read);  // a reader brings it up to date too
    EXPECT_EQ(store.schema_version(), static_cast<std::int64_t>(records_migrations().size()));
    EXPECT_EQ(sql_text(file, "SELECT name FROM sqlite_master WHERE name = 'sessions_by_trainee'"), "sessions_by_trainee");
    ASSERT_EQ(store.list().size(), 1u);
    EXPECT_EQ(store.list()[0].id, t.id);
}

// Found by the records fuzz target: a row whose text is not UTF-8 (a hand edit, another
// program's export) made every JSON view of the records throw -- `cave records --json`,
// the console's history, xAPI. Read back, the bad bytes are replacement characters.
TEST(Records, ARowThatIsNotUtf8IsReadBackAsValidText) {
    const auto file = fresh_file("not-utf8");
    TrainingRecord t = sample("trainee-8", "residential", "2026-12-20T12:00:00Z");
    RecordStore(file).add(t);
    {
        SqliteDatabase db(file, SqliteDatabase::Mode::read_write);
        db.exec("UPDATE sessions SET trainee = CAST(X'747261696E6565B7' AS TEXT), reason = CAST(X'C3' AS TEXT)");
    }
    RecordStore store(file, RecordStore::Access::read);
    const auto records = store.list();
    ASSERT_EQ(records.size(), 1u);
    EXPECT_EQ(records[0].trainee, "trainee\xEF\xBF\xBD");
    EXPECT_EQ(records[0].reason, "\xEF\xBF\xBD");
    EXPECT_NO_THROW((void)to_json(records[0]).dump());
    EXPECT_NO_THROW((void)records_csv(records));
}

// A version this program cannot migrate from: a newer program's, or a negative one (found
// by the records fuzz target, tests/fuzz/records_fuzz.cpp: the migrations are indexed by
// the version a database claims, and -1 read before the first).
TEST(Records, ADatabaseOfAVersionThisProgramCannotMigrateIsRefusedAndLeftAsItIs) {
    const std::pair<int, std::string> cases[] = {{99, "version 99, made by a newer cave"}, {-1, "claims schema version -1, which no cave writes"}};
    for (const auto& [version, message] : cases) {
        const auto file = fresh_file("version" + std::to_string(version));
        RecordStore(file).add(sample("trainee-4", "residential", "2026-12-20T12:00:00Z"));
        { SqliteDatabase(file, SqliteDatabase::Mode::read_write).exec("PRAGMA user_version = " + std::to_string(version)); }
        const std::string before = sha256_file_hex(file);
        for (const auto access : {RecordStore::Access::write, RecordStore::Access::read}) {
            const std::string e = error_of([&] { RecordStore store(file, access); });
            EXPECT_NE(e.find(file.string()), std::string::npos) << e;
            EXPECT_NE(e.find(message), std::string::npos) << e;
        }
        EXPECT_EQ(sha256_file_hex(file), before);
    }
}

TEST(Records, AReaderGoesOnWhileASessionWrites) {
    const auto file = fresh_file("concurrent");
    RecordStore writer(file);
    writer.add(sample("trainee-5", "residential", "2026-12-20T12:00:00Z"));
    // A second writer in the middle of its transaction: a reader sees the committed record
    // at once, neither blocked nor seeing the uncommitted one.
    SqliteDatabase busy(file, SqliteDatabase::Mode::read_write);
    busy.exec("BEGIN IMMEDIATE");
    insert_copy(busy, "uncommitted");
    RecordStore reader(file, RecordStore::Access::read);
    EXPECT_EQ(reader.list().size(), 1u);
    busy.exec("COMMIT");
    EXPECT_EQ(reader.list().size(), 2u);
}

TEST(Records, AWriterThatStaysLockedGetsAClearError) {
    const auto file = fresh_file("locked");
    RecordStore store(file);
    SqliteDatabase other(file, SqliteDatabase::Mode::read_write);
    other.exec("BEGIN EXCLUSIVE");
    const std::string e = error_of([&] { store.add(sample("trainee-6", "residential", "2026-12-20T12:00:00Z")); });
    EXPECT_NE(e.find(file.string()), std::string::npos) << e;
    EXPECT_NE(e.find("locked"), std::string::npos) << e;
    other.exec("ROLLBACK");
    store.add(sample("trainee-6", "residential", "2026-12-20T12:00:00Z"));  // and works once it is free
    EXPECT_EQ(store.list().size(), 1u);
}

TEST(Records, ACrashLosesNoCommittedRecord) {
    const auto file = fresh_file("crash");
    const TrainingRecord kept = sample("trainee-7", "residential", "2026-12-20T12:00:00Z");
    const pid_t child = fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
        // The session process: one record committed, a second one half-written, then killed.
        RecordStore store(file);
        store.add(kept);
        SqliteDatabase db(file, SqliteDatabase::Mode::read_write);
        db.exec("BEGIN IMMEDIATE");
        insert_copy(db, "torn");
        raise(SIGKILL);
        _exit(0);
    }
    int status = 0;
    ASSERT_EQ(waitpid(child, &status, 0), child);
    ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL);
    RecordStore store(file);
    const auto all = store.list();
    ASSERT_EQ(all.size(), 1u);
    EXPECT_EQ(all[0].id, kept.id);
    EXPECT_EQ(sql_text(file, "PRAGMA integrity_check"), "ok");
}

TEST(Records, ACorruptFileIsNamedAndNotOverwritten) {
    const auto file = fresh_file("corrupt");
    std::ofstream(file) << "this is a report, not a database\n";
    const std::string before = sha256_file_hex(file);
    for (const auto access : {RecordStore::Access::write, RecordStore::Access::read}) {
        const std::string e = error_of([&] { RecordStore store(file, access); });
        EXPECT_NE(e.find(file.string()), std::string::npos) << e;
        EXPECT_NE(e.find("not a database"), std::string::npos) << e;
    }
    EXPECT_EQ(sha256_file_hex(file), before);
}

TEST(Records, AReaderOfAMissingDatabaseSaysSoAndMakesNone) {
    const auto file = fresh_file("missing");
    const std::string e = error_of([&] { RecordStore store(file, RecordStore::Access::read); });
    EXPECT_NE(e.find("no records database"), std::string::npos) << e;
    EXPECT_FALSE(std::filesystem::exists(file));
}

// Root writes any file, so the writer here is a process without the right to: the
// database's owner keeps it, another user may only read it.
TEST(Records, AReadOnlyDatabaseGetsAClearErrorAndStaysReadable) {
    const auto file = fresh_file("read_only");
    RecordStore(file).add(sample("trainee-8", "residential", "2026-12-20T12:00:00Z"));
    std::filesystem::permissions(file, std::filesystem::perms::owner_read | std::filesystem::perms::group_read | std::filesystem::perms::others_read);
    std::filesystem::permissions(file.parent_path(), std::filesystem::perms::owner_all | std::filesystem::perms::group_read |
                                                         std::filesystem::perms::group_exec | std::filesystem::perms::others_read |
                                                         std::filesystem::perms::others_exec);
    for (auto dir = file.parent_path().parent_path(); dir != dir.root_path(); dir = dir.parent_path()) {
        std::error_code ec;  // the folders above: passable for the other user
        std::filesystem::permissions(dir, std::filesystem::perms::others_exec, std::filesystem::perm_options::add, ec);
    }
    const pid_t child = fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
        // nobody, and none of root's groups (a folder's group bits would speak for root's).
        if (geteuid() == 0 && (setgroups(0, nullptr) != 0 || setgid(65534) != 0 || setuid(65534) != 0)) _exit(10);
        try {
            RecordStore store(file);
            _exit(11);  // opened for writing: wrong
        } catch (const RecordsError& e) {
            const std::string what = e.what();
            if (what.find(file.string()) == std::string::npos || what.find("read-only") == std::string::npos) _exit(12);
        }
        _exit(0);
    }
    int status = 0;
    ASSERT_EQ(waitpid(child, &status, 0), child);
    ASSERT_TRUE(WIFEXITED(status));
    EXPECT_EQ(WEXITSTATUS(status), 0);
    std::filesystem::permissions(file, std::filesystem::perms::owner_write, std::filesystem::perm_options::add);
    EXPECT_EQ(RecordStore(file, RecordStore::Access::read).list().size(), 1u);
}

TEST(Records, TwoSessionsOpeningANewDatabaseAtOnceMigrateItOnce) {
    const auto file = fresh_file("race");
    std::vector<pid_t> children;
    for (int i = 0; i < 4; ++i) {
        const pid_t child = fork();
        ASSERT_GE(child, 0);
        if (child == 0) {
            try {
                RecordStore(file).add(sample("trainee-9", "residential", "2026-12-20T12:00:00Z"));
            } catch (const std::exception&) {
                _exit(1);
            }
            _exit(0);
        }
        children.push_back(child);
    }
    for (const pid_t child : children) {
        int status = 0;
        ASSERT_EQ(waitpid(child, &status, 0), child);
        EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
    }
    EXPECT_EQ(RecordStore(file, RecordStore::Access::read).list().size(), 4u);
}

TEST(Records, CsvQuotesWhatNeedsIt) {
    TrainingRecord t = sample("trainee-10", "residential", "2026-12-20T12:00:00Z");
    t.reason = "out, \"finally\"";
    t.sweep_s.reset();
    const std::string csv = records_csv({t});
    EXPECT_EQ(csv.substr(0, csv.find("\r\n")).find("id,trainee,scenario,started_at"), 0u);
    EXPECT_NE(csv.find(",\"out, \"\"finally\"\"\","), std::string::npos) << csv;
    EXPECT_NE(csv.find(",3.000,,30.500,"), std::string::npos) << csv;  // squeeze, no sweep, out at
}

TEST(Records, AReportBecomesARecord) {
    const Json report = {{"scenario", "residential"},
                         {"title", "Kitchen fire"},
                         {"outcome", "extinguished"},
                         {"reason", "the fire is out"},
                         {"duration_s", 40.5},
                         {"score", 75},
                         {"pass_mark", 70},
                         {"passed", true},
                         {"pass", {{"pull", 1.0}, {"aim", 2.0}, {"squeeze", nullptr}, {"sweep", nullptr}}},
                         {"time_to_extinguish_s", nullptr},
                         {"agent_used_kg", 3.5},
                         {"state_hash", "0x1"},
                         {"trainee", "trainee-11"}};
    const TrainingRecord t = record_from_report(report);
    EXPECT_EQ(t.trainee, "trainee-11");
    EXPECT_EQ(t.score, 75);
    EXPECT_TRUE(t.passed);
    EXPECT_EQ(t.aim_s, 2.0);
    EXPECT_FALSE(t.squeeze_s);
    Json broken = report;
    broken.erase("score");
    EXPECT_THROW(record_from_report(broken), ConfigError);
}

TEST(Records, TimesAreIso8601) {
    EXPECT_EQ(iso8601_utc(std::chrono::system_clock::from_time_t(1798056702)), "2026-12-23T20:11:42Z");
    EXPECT_EQ(iso8601_duration(41.014), "PT41.01S");
    const std::string id = new_uuid();
    EXPECT_EQ(id.size(), 36u);
    EXPECT_EQ(id[14], '4');
    EXPECT_NE(id, new_uuid());
}

}  // namespace
}  // namespace cave
