// What a file on disk is, judged from its bytes before SQLite opens it: missing, empty, not an
// SQLite database, truncated, or an SQLite database with a given schema version. Reading the
// 100-byte header ourselves lets a database of a newer schema be refused without SQLite ever
// opening it, so not even a -wal or -shm file appears beside it.
#pragma once

#include <cstdint>
#include <string>

namespace magellan::storage {

// Marks magellan databases (PRAGMA application_id), so an unrelated SQLite file is not taken
// for an empty magellan database. "MgLn" in ASCII.
inline constexpr std::uint32_t kApplicationId = 0x4D674C6E;

struct DatabaseFile {
  enum class Kind {
    kMissing,     // no such file
    kNotRegular,  // a directory or device
    kUnreadable,  // exists but cannot be read (permissions, I/O error)
    kEmpty,       // zero bytes: SQLite takes it for an empty database
    kNotSqlite,   // the SQLite header is not there
    kTruncated,   // shorter than its header says
    kSqlite,      // a plausible SQLite database
  };
  Kind kind = Kind::kMissing;
  std::uint64_t size_bytes = 0;
  bool has_wal = false;             // a -wal file beside it: header fields may be stale
  std::uint32_t user_version = 0;   // PRAGMA user_version from the header (kSqlite, kTruncated)
  std::uint32_t application_id = 0; // PRAGMA application_id from the header
  std::uint32_t page_size = 0;      // bytes
  std::uint32_t page_count = 0;     // from the header when it is valid, else 0
  std::string problem;              // for every kind but kSqlite: what is wrong, in words
};

// Reads the file's header; never writes, never throws for file-level faults.
DatabaseFile inspect_database_file(const std::string& path);

}  // namespace magellan::storage
