// libFuzzer target for the training records read back (record_store.hpp): the database is
// a file on the instructor's machine that another program, a hand edit, a disk error or a
// newer cave may have changed. The first byte picks what the input is:
//   0: the schema version (i64) a database claims -- migrations are indexed by it;
//   1: one session row, column by column (a type byte, then an integer, a real or a text),
//      inserted behind RecordStore's back as a hand edit would, then read back, listed,
//      found by a prefix of its id, written as CSV and as xAPI statements;
//   2: the bytes of the database file itself.
// Whatever the file holds, the answer is a record read or a RecordsError naming the file.
// Build and run: tools/fuzz [seconds] --only records
#include <algorithm>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <string>

#include "cave/records/record_store.hpp"
#include "cave/records/sqlite.hpp"
#include "cave/records/xapi.hpp"
#include "fuzz_file.hpp"

namespace {

struct Input {
    const std::uint8_t* data;
    std::size_t size;
    std::size_t pos = 0;
    std::uint8_t u8() { return pos < size ? data[pos++] : 0; }
    std::uint64_t u64() {
        std::uint64_t v = 0;
        for (int i = 0; i < 8; ++i) v |= static_cast<std::uint64_t>(u8()) << (8 * i);
        return v;
    }
    std::string text() {
        const std::size_t n = std::min<std::size_t>(u8(), size - std::min(pos, size));
        std::string s(reinterpret_cast<const char*>(data + pos), n);
        pos += n;
        return s;
    }
};

void remove_database(const std::filesystem::path& file) {
    std::error_code ec;
    for (const char* suffix : {"", "-wal", "-shm", "-journal"}) std::filesystem::remove(file.string() + suffix, ec);
}

void read_back(const std::filesystem::path& file) {
    cave::RecordStore store(file, cave::RecordStore::Access::read);
    const auto records = store.list();
    for (const auto& r : records) {
        bool ambiguous = false;
        (void)store.find(r.id.substr(0, r.id.size() / 2), &ambiguous);
        (void)cave::to_json(r).dump();
    }
    (void)cave::records_csv(records);
    (void)cave::xapi_statements(records, cave::XapiSettings{}).dump();
}

// A row of the sessions table, each column as the input says: NOT NULL columns never get
// NULL (SQLite refuses the insert), but any column may get any other type.
void insert_row(cave::SqliteDatabase& db, Input& in) {
    constexpr int columns = 22;
    constexpr bool nullable[columns + 1] = {false, false, false, false, false, false, false, false, false, false, false, false,
                                            true,  true,  true,  true,  true,  false, false, false, false, false, false};
    cave::SqliteStatement s = db.prepare(
        "INSERT INTO sessions VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12, ?13, ?14, ?15, ?16, ?17, ?18, ?19, ?20, ?21, ?22)");
    for (int c = 1; c <= columns; ++c) {
        switch (in.u8() % 4) {
            case 0: s.bind(c, static_cast<std::int64_t>(in.u64())); break;
            case 1: {
                const std::uint64_t bits = in.u64();
                double v;
                std::memcpy(&v, &bits, sizeof v);
                s.bind(c, v);
                break;
            }
            case 2:
                if (nullable[c]) {
                    s.bind_null(c);
                    break;
                }
                [[fallthrough]];
            default: s.bind(c, in.text());
        }
    }
    s.run();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    if (size < 1) return 0;
    const std::filesystem::path file = cave::fuzz::write_input("records.sqlite", nullptr, 0);
    remove_database(file);
    Input in{data + 1, size - 1};
    try {
        switch (data[0] % 3) {
            case 0: {
                {
                    cave::RecordStore made(file);
                }
                {
                    cave::SqliteDatabase db(file, cave::SqliteDatabase::Mode::read_write);
                    db.exec("PRAGMA user_version = " + std::to_string(static_cast<std::int64_t>(in.u64())));
                }
                read_back(file);
                cave::RecordStore writer(file);
                break;
            }
            case 1: {
                {
                    cave::RecordStore made(file);
                }
                {
                    cave::SqliteDatabase db(file, cave::SqliteDatabase::Mode::read_write);
                    while (in.pos < in.size) insert_row(db, in);
                }
                read_back(file);
                break;
            }
            default: {
                (void)cave::fuzz::write_input("records.sqlite", in.data, in.size);
                read_back(file);
                cave::RecordStore writer(file);
                (void)writer.list();
            }
        }
    } catch (const cave::RecordsError&) {}
    return 0;
}
