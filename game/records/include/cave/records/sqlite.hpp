#pragma once
// A thin RAII wrapper over SQLite's C API (Debian's libsqlite3): a connection and prepared
// statements, errors as RecordsError naming the database file and SQLite's own message.
// Nothing more than the training records need.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>

struct sqlite3;
struct sqlite3_stmt;

namespace cave {

class RecordsError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

class SqliteStatement;

class SqliteDatabase {
public:
    enum class Mode { read_write_create, read_write, read_only };
    // Throws RecordsError naming the file when it cannot be opened.
    SqliteDatabase(const std::filesystem::path& file, Mode mode);
    ~SqliteDatabase();
    SqliteDatabase(const SqliteDatabase&) = delete;
    SqliteDatabase& operator=(const SqliteDatabase&) = delete;

    void exec(std::string_view sql);  // one or more statements, no results
    SqliteStatement prepare(std::string_view sql);
    std::int64_t user_version();
    // True when SQLite opened the file read-only (no write permission, a read-only medium).
    bool read_only() const;
    const std::filesystem::path& file() const { return file_; }
    // "FILE: WHAT: SQLite's message" for an error of this connection.
    [[noreturn]] void fail(std::string_view what) const;

private:
    friend class SqliteStatement;
    std::filesystem::path file_;
    sqlite3* db_ = nullptr;
};

class SqliteStatement {
public:
    SqliteStatement(SqliteStatement&& other) noexcept;
    SqliteStatement& operator=(SqliteStatement&&) = delete;
    SqliteStatement(const SqliteStatement&) = delete;
    ~SqliteStatement();

    // Parameters count from 1, as in SQL (?1, ?2, ...).
    SqliteStatement& bind(int index, std::string_view text);
    SqliteStatement& bind(int index, std::int64_t value);
    SqliteStatement& bind(int index, double value);
    SqliteStatement& bind(int index, const std::optional<double>& value);  // NULL when none
    SqliteStatement& bind_null(int index);
    // Steps once: true while there is a row to read.
    bool step();
    void run();  // steps to the end (an INSERT, an UPDATE)

    // "" for NULL. Valid UTF-8 whatever the file holds (cave/core/utf8.hpp: each bad byte a
    // replacement character): a row may have been edited by hand or by another program, and
    // a record goes into JSON (the console, `cave records --json`, xAPI), which cannot hold
    // a bad byte.
    std::string text(int column) const;
    std::int64_t integer(int column) const;
    double real(int column) const;
    std::optional<double> optional_real(int column) const;
    bool is_null(int column) const;

private:
    friend class SqliteDatabase;
    SqliteStatement(const SqliteDatabase& db, sqlite3_stmt* statement) : db_(&db), statement_(statement) {}
    const SqliteDatabase* db_;
    sqlite3_stmt* statement_;
};

// A transaction: committed by commit(), rolled back if it goes out of scope before.
class SqliteTransaction {
public:
    explicit SqliteTransaction(SqliteDatabase& db) : db_(db) { db_.exec("BEGIN IMMEDIATE"); }
    ~SqliteTransaction();
    void commit();

private:
    SqliteDatabase& db_;
    bool done_ = false;
};

}  // namespace cave
