// The magellan database file (docs/storage.md): opening with the pragmas every connection
// needs, refusing files it does not understand, migrating the schema in one transaction, and
// the transaction wrappers the stores and the host write through.
#pragma once

#include <SQLiteCpp/Database.h>
#include <SQLiteCpp/Transaction.h>
#include <memory>
#include <string>
#include <string_view>

#include "storage/storage_error.hpp"

namespace magellan::storage {

enum class OpenMode {
  kReadOnly,   // the file must hold the current schema; the database file is never written
               // (SQLite may rebuild the -shm index after a writer crashed, see open_read_only)
  kReadWrite,  // created when missing or empty, migrated to the current schema
};

struct DatabaseOptions {
  // How long a statement waits for another connection's lock (the console and the onboard
  // program may share a file) before failing with "database is locked".
  int busy_timeout_ms = 5000;
  // synchronous=FULL syncs the WAL on every commit, so a committed batch survives a power
  // cut, not only a crash of the program (NORMAL would only guarantee the latter with WAL).
  // A robot's battery can die at any moment; the host commits about ten times a second.
  bool synchronous_full = true;
  // Run SQLite's quick_check on open and refuse a damaged file (a few milliseconds for a map
  // database). `db check` turns it off to report the damage in detail instead.
  bool verify_on_open = true;
  // Read only: take a file that is empty or holds an SQLite database with no tables and
  // user_version 0 -- what a writer killed before its first commit leaves, and what opening
  // for writing would initialise -- for a blank database (blank()) instead of refusing it.
  bool accept_blank = false;
};

class Database {
 public:
  // Opens path. Throws StorageError naming the file and the problem when it is missing (read
  // only), not an SQLite database, damaged (fails quick_check), holds no magellan schema (read
  // only), or was written by a newer program (a newer schema is refused before SQLite opens
  // the file). A refused file is left as it was.
  Database(std::string path, OpenMode mode, DatabaseOptions options = {});
  ~Database();
  Database(const Database&) = delete;
  Database& operator=(const Database&) = delete;

  const std::string& path() const { return path_; }
  OpenMode mode() const { return mode_; }
  // The schema version the file was at before this open (0 for a new file).
  int opened_version() const { return opened_version_; }
  // Opened read only with accept_blank, the file holds no schema and no data: there is no
  // connection (sql() must not be used).
  bool blank() const { return blank_; }

  // The SQLiteCpp connection; stores run their statements on it.
  SQLite::Database& sql() { return *db_; }

  // Throws StorageError(path, what).
  [[noreturn]] void fail(const std::string& what) const;

  // Runs f, turning an SQLite::Exception into a StorageError "path: <action>: <sqlite message>".
  template <typename F>
  decltype(auto) guarded(std::string_view action, F&& f) {
    try {
      return f();
    } catch (const SQLite::Exception& e) {
      fail(std::string(action) + ": " + e.what());
    }
  }

 private:
  void open_read_only(const DatabaseOptions& options);
  void open_read_write(const DatabaseOptions& options);
  int read_user_version();
  void verify(const DatabaseOptions& options);

  std::string path_;
  OpenMode mode_;
  int opened_version_ = 0;
  bool blank_ = false;
  std::unique_ptr<SQLite::Database> db_;  // owned connection
};

// One transaction for one batch of writes (what the controller reported after a tick): all of
// it is in the file after commit(), none of it if the Batch is destroyed first. BEGIN
// IMMEDIATE takes the write lock up front, so a batch never fails half-way on a lock.
class Batch {
 public:
  explicit Batch(Database& db);
  ~Batch() = default;  // rolls back unless committed
  Batch(const Batch&) = delete;
  Batch& operator=(const Batch&) = delete;

  void commit();

 private:
  Database& db_;
  std::unique_ptr<SQLite::Transaction> tx_;
};

// A read of several statements that must see one state of the file (a map and its links):
// a writer committing meanwhile is seen wholly or not at all (WAL snapshot isolation).
class ReadTransaction {
 public:
  explicit ReadTransaction(Database& db);
  ~ReadTransaction() = default;  // ends the read
  ReadTransaction(const ReadTransaction&) = delete;
  ReadTransaction& operator=(const ReadTransaction&) = delete;

 private:
  std::unique_ptr<SQLite::Transaction> tx_;
};

// Makes one store operation all-or-nothing: its own IMMEDIATE transaction when none is open,
// a savepoint inside an open Batch.
class Atomic {
 public:
  explicit Atomic(Database& db);
  ~Atomic();  // rolls back to the savepoint unless released
  Atomic(const Atomic&) = delete;
  Atomic& operator=(const Atomic&) = delete;

  void release();

 private:
  Database& db_;
  std::unique_ptr<SQLite::Transaction> tx_;  // set when not nested in a transaction
  bool done_ = false;
};

}  // namespace magellan::storage
