#include "cave/records/sqlite.hpp"

#include <sqlite3.h>

#include "cave/core/utf8.hpp"

namespace cave {

SqliteDatabase::SqliteDatabase(const std::filesystem::path& file, Mode mode) : file_(file) {
    const int flags = mode == Mode::read_only    ? SQLITE_OPEN_READONLY
                      : mode == Mode::read_write ? SQLITE_OPEN_READWRITE
                                                 : SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE;
    if (sqlite3_open_v2(file.c_str(), &db_, flags | SQLITE_OPEN_FULLMUTEX, nullptr) != SQLITE_OK) {
        const std::string why = db_ ? sqlite3_errmsg(db_) : "out of memory";
        sqlite3_close(db_);
        db_ = nullptr;
        throw RecordsError(file.string() + ": cannot open the records database: " + why);
    }
    sqlite3_extended_result_codes(db_, 1);
    // A writer holding the database briefly (another session ending) is waited for.
    sqlite3_busy_timeout(db_, 3000);
}

SqliteDatabase::~SqliteDatabase() { sqlite3_close_v2(db_); }

void SqliteDatabase::fail(std::string_view what) const { throw RecordsError(file_.string() + ": " + std::string(what) + ": " + sqlite3_errmsg(db_)); }

void SqliteDatabase::exec(std::string_view sql) {
    char* message = nullptr;
    if (sqlite3_exec(db_, std::string(sql).c_str(), nullptr, nullptr, &message) != SQLITE_OK) {
        const std::string why = message ? message : sqlite3_errmsg(db_);
        sqlite3_free(message);
        throw RecordsError(file_.string() + ": " + why);
    }
}

SqliteStatement SqliteDatabase::prepare(std::string_view sql) {
    sqlite3_stmt* statement = nullptr;
    if (sqlite3_prepare_v2(db_, sql.data(), static_cast<int>(sql.size()), &statement, nullptr) != SQLITE_OK) fail("cannot prepare a query");
    return SqliteStatement(*this, statement);
}

bool SqliteDatabase::read_only() const { return sqlite3_db_readonly(db_, "main") == 1; }

std::int64_t SqliteDatabase::user_version() {
    SqliteStatement s = prepare("PRAGMA user_version");
    s.step();
    return s.integer(0);
}

SqliteStatement::SqliteStatement(SqliteStatement&& other) noexcept : db_(other.db_), statement_(other.statement_) { other.statement_ = nullptr; }

SqliteStatement::~SqliteStatement() { sqlite3_finalize(statement_); }

SqliteStatement& SqliteStatement::bind(int index, std::string_view text) {
    if (sqlite3_bind_text(statement_, index, text.data(), static_cast<int>(text.size()), SQLITE_TRANSIENT) != SQLITE_OK) db_->fail("cannot bind");
    return *this;
}

SqliteStatement& SqliteStatement::bind(int index, std::int64_t value) {
    if (sqlite3_bind_int64(statement_, index, value) != SQLITE_OK) db_->fail("cannot bind");
    return *this;
}

SqliteStatement& SqliteStatement::bind(int index, double value) {
    if (sqlite3_bind_double(statement_, index, value) != SQLITE_OK) db_->fail("cannot bind");
    return *this;
}

SqliteStatement& SqliteStatement::bind(int index, const std::optional<double>& value) { return value ? bind(index, *value) : bind_null(index); }

SqliteStatement& SqliteStatement::bind_null(int index) {
    if (sqlite3_bind_null(statement_, index) != SQLITE_OK) db_->fail("cannot bind");
    return *this;
}

bool SqliteStatement::step() {
    const int rc = sqlite3_step(statement_);
    if (rc == SQLITE_ROW) return true;
    if (rc == SQLITE_DONE) return false;
    db_->fail("query failed");
}

void SqliteStatement::run() {
    while (step()) {}
}

std::string SqliteStatement::text(int column) const {
    const auto* p = sqlite3_column_text(statement_, column);
    if (!p) return {};
    return valid_utf8(std::string(reinterpret_cast<const char*>(p), static_cast<std::size_t>(sqlite3_column_bytes(statement_, column))));
}

std::int64_t SqliteStatement::integer(int column) const { return sqlite3_column_int64(statement_, column); }
double SqliteStatement::real(int column) const { return sqlite3_column_double(statement_, column); }
bool SqliteStatement::is_null(int column) const { return sqlite3_column_type(statement_, column) == SQLITE_NULL; }
std::optional<double> SqliteStatement::optional_real(int column) const {
    if (is_null(column)) return std::nullopt;
    return real(column);
}

SqliteTransaction::~SqliteTransaction() {
    if (done_) return;
    try {
        db_.exec("ROLLBACK");
    } catch (const RecordsError&) {
        // Nothing more to undo: SQLite rolled it back itself.
    }
}

void SqliteTransaction::commit() {
    db_.exec("COMMIT");
    done_ = true;
}

}  // namespace cave
