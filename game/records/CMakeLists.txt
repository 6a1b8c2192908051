# game/records: the training records -- finished sessions in a SQLite database (a thin RAII
# wrapper over SQLite's C API, a versioned schema with migrations, WAL), listed, shown and
# exported as CSV or xAPI 1.0.3 statements. Knows no session: a record is made from a
# session's report.
cave_module(records
  SOURCES
    src/sqlite.cpp
    src/training_record.cpp
    src/record_store.cpp
    src/xapi.cpp
  PUBLIC_DEPS cave::core
  PRIVATE_DEPS PkgConfig::sqlite3)
