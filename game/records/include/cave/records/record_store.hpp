#pragma once
// The training records: a SQLite database of finished sessions (one row each), for the
// instructor's history of a trainee (`cave records`) and for learning platforms (CSV, xAPI).
// $XDG_DATA_HOME/cave/records.sqlite unless another file is named.
//
// The schema is versioned (PRAGMA user_version) and migrated forward on open; a database
// from a newer program is refused, not changed. WAL mode: readers (the console, `cave
// records list`) go on while a session writes, and each record is one transaction with
// synchronous=FULL, so a crash loses no committed record.
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "cave/records/sqlite.hpp"
#include "cave/records/training_record.hpp"

namespace cave {

// One step of the schema: version N's migration makes version N from N - 1.
struct RecordsMigration {
    std::string what;  // for messages
    std::function<void(SqliteDatabase&)> apply;
};
const std::vector<RecordsMigration>& records_migrations();

struct RecordFilter {
    std::optional<std::string> trainee, scenario;
    std::optional<std::string> since;  // ISO 8601 date or time (UTC); sessions started then or later
};

class RecordStore {
public:
    enum class Access { write, read };
    // Opens (a writer creates it and its folder) and migrates. Throws RecordsError naming
    // the file: not a database, corrupt, read-only for a writer, from a newer program.
    explicit RecordStore(const std::filesystem::path& file, Access access = Access::write,
                         const std::vector<RecordsMigration>& migrations = records_migrations());

    // $XDG_DATA_HOME/cave/records.sqlite ($HOME/.local/share/... without it).
    static std::filesystem::path default_path();

    void add(const TrainingRecord& record);
    // Oldest first.
    std::vector<TrainingRecord> list(const RecordFilter& filter = {});
    // By id or a prefix of it that only one record has; none otherwise (ambiguous() tells).
    std::optional<TrainingRecord> find(const std::string& id_or_prefix, bool* ambiguous = nullptr);
    std::int64_t schema_version() { return db_.user_version(); }
    const std::filesystem::path& file() const { return db_.file(); }

private:
    SqliteDatabase db_;
};

// The records as CSV (RFC 4180: a header row, fields quoted where needed).
std::string records_csv(const std::vector<TrainingRecord>& records);

}  // namespace cave
