#include "storage/database.hpp"

#include <SQLiteCpp/Statement.h>
#include <unistd.h>

#include <bit>
#include <cctype>
#include <cstdio>
#include <filesystem>
#include <sqlite3.h>

#include "storage/database_file.hpp"
#include "storage/migrations.hpp"

namespace magellan::storage {

namespace {

std::string hex32(std::uint32_t v) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "0x%08X", v);
  return buf;
}

// Schema versions beyond this many past the latest are not taken for a newer magellan's: the
// project adds a version or two a year, and a flipped bit in the header makes thousands.
constexpr std::uint32_t kPlausibleNewerVersions = 8;

// Refuses a schema this program cannot read, or a file another program owns. Called from the
// header alone (before SQLite opens the file) and again through SQLite, which sees the WAL.
void check_schema(const Database& db, std::uint32_t user_version, std::uint32_t application_id) {
  const auto latest = static_cast<std::uint32_t>(latest_schema_version());
  // An id a bit or two away from magellan's is damage to a magellan file, not another program.
  const int id_bits = std::popcount(application_id ^ kApplicationId);
  if (application_id != 0 && id_bits > 0 && id_bits <= 2)
    db.fail("has a damaged header: its application_id " + hex32(application_id) + " differs from " +
            "magellan's " + hex32(kApplicationId) + " in " + std::to_string(id_bits) +
            (id_bits == 1 ? " bit" : " bits") + ". The file was left untouched; restore it from a "
            "copy, or run `magellan db check` to see what else is damaged");
  if (application_id != 0 && application_id != kApplicationId)
    db.fail("is an SQLite database of another program (application_id " + hex32(application_id) +
            "), not a magellan database; it was left untouched");
  if (user_version > latest + kPlausibleNewerVersions)
    db.fail("has schema version " + std::to_string(user_version) + " in its header, far beyond " +
            "this program's " + std::to_string(latest) + ": the header is most likely damaged (a "
            "newer magellan would be a version or two ahead). The file was left untouched; run "
            "`magellan db check`, or restore it from a copy");
  if (user_version > latest)
    db.fail("was written by a newer magellan: schema version " + std::to_string(user_version) +
            ", this program understands versions up to " + std::to_string(latest) +
            ". The file was left untouched; use a newer magellan to open it");
  if (application_id == 0 && user_version != 0)
    db.fail("is an SQLite database with user_version " + std::to_string(user_version) +
            " but no magellan application id: not a magellan database; it was left untouched");
}

std::int64_t single_int(SQLite::Database& db, const char* sql) {
  SQLite::Statement q(db, sql);
  if (!q.executeStep()) return 0;
  return q.getColumn(0).getInt64();
}

// A file: URI for sqlite3_open_v2 (percent-encoding what URIs reserve).
std::string file_uri(const std::string& path, const char* query) {
  std::string uri = "file:";
  for (const char c : path) {
    const auto u = static_cast<unsigned char>(c);
    if (std::isalnum(u) || c == '/' || c == '.' || c == '-' || c == '_' || c == '~') {
      uri += c;
    } else {
      char esc[4];
      std::snprintf(esc, sizeof esc, "%%%02X", u);
      uri += esc;
    }
  }
  return uri + "?" + query;
}

bool folder_writable(const std::string& path) {
  std::filesystem::path folder = std::filesystem::path(path).parent_path();
  if (folder.empty()) folder = ".";
  return ::access(folder.c_str(), W_OK) == 0;
}

int user_tables(SQLite::Database& db) {
  return static_cast<int>(single_int(
      db, "SELECT count(*) FROM sqlite_schema WHERE type = 'table' AND name NOT LIKE 'sqlite_%'"));
}

}  // namespace

Database::Database(std::string path, OpenMode mode, DatabaseOptions options)
    : path_(std::move(path)), mode_(mode) {
  using Kind = DatabaseFile::Kind;
  const DatabaseFile file = inspect_database_file(path_);
  switch (file.kind) {
    case Kind::kMissing:
      if (mode_ == OpenMode::kReadOnly) fail("no such file");
      break;
    case Kind::kEmpty:
      if (mode_ == OpenMode::kReadOnly && options.accept_blank) {
        blank_ = true;
        return;
      }
      if (mode_ == OpenMode::kReadOnly) fail("holds no magellan schema (the file is empty)");
      break;
    case Kind::kSqlite:
      // Without a -wal file the header is the whole truth: refuse before SQLite opens it.
      if (!file.has_wal) check_schema(*this, file.user_version, file.application_id);
      break;
    case Kind::kNotRegular:
    case Kind::kUnreadable:
    case Kind::kNotSqlite:
    case Kind::kTruncated:
      fail(file.problem);
  }
  if (mode_ == OpenMode::kReadOnly)
    open_read_only(options);
  else
    open_read_write(options);
}

Database::~Database() = default;

void Database::fail(const std::string& what) const { throw StorageError(path_, what); }

int Database::read_user_version() {
  const std::int64_t v = single_int(*db_, "PRAGMA user_version");
  const auto app = static_cast<std::uint32_t>(single_int(*db_, "PRAGMA application_id"));
  check_schema(*this, static_cast<std::uint32_t>(v), app);
  return static_cast<int>(v);
}

void Database::open_read_only(const DatabaseOptions& options) {
  // After a crash of a writer the WAL index must be rebuilt before anyone can read, and SQLite
  // refuses that to a read-only connection (SQLITE_READONLY_RECOVERY). So open with write
  // access when the file allows it: recovery writes only the -shm file, query_only refuses
  // every change, and with no checkpoint on close the database file itself is never written.
  guarded("cannot open for reading", [&] {
    // A hot rollback journal (not ours: magellan uses WAL) would be rolled back into the file
    // by a writable connection, so then stay strictly read-only.
    std::error_code ec;
    const bool hot_journal = std::filesystem::exists(path_ + "-journal", ec);
    const bool wal = std::filesystem::exists(path_ + "-wal", ec);
    // In a folder this program cannot write (a read-only medium, another user's files) a WAL
    // database cannot get its -shm index, and SQLite refuses even to read it. With no -wal
    // beside it the file is the whole database and nobody can be writing it (a writer would
    // need that -wal), so it may be opened as immutable: no locks, no -shm.
    if (!folder_writable(path_) && !wal && !hot_journal) {
      db_ = std::make_unique<SQLite::Database>(file_uri(path_, "immutable=1"),
                                               SQLite::OPEN_READONLY | SQLite::OPEN_URI,
                                               options.busy_timeout_ms);
    } else if (!hot_journal) {
      try {
        db_ = std::make_unique<SQLite::Database>(path_, SQLite::OPEN_READWRITE,
                                                 options.busy_timeout_ms);
      } catch (const SQLite::Exception&) {
        // No write permission: a plain read-only connection still reads a recovered file.
      }
    }
    if (!db_)
      db_ = std::make_unique<SQLite::Database>(path_, SQLite::OPEN_READONLY, options.busy_timeout_ms);
    sqlite3_db_config(db_->getHandle(), SQLITE_DBCONFIG_NO_CKPT_ON_CLOSE, 1, nullptr);
    db_->exec("PRAGMA query_only = ON");
  });
  const int version = guarded("cannot read the schema version", [&] { return read_user_version(); });
  opened_version_ = version;
  if (version == 0) {
    const int tables = guarded("cannot read the schema", [&] { return user_tables(*db_); });
    if (tables == 0 && options.accept_blank) {
      blank_ = true;
      db_.reset();
      return;
    }
    fail("holds no magellan schema (user_version 0, " +
         (tables == 0 ? std::string("no tables") : std::to_string(tables) + " tables of another program") +
         ")");
  }
  if (version < latest_schema_version()) {
    // An older file is upgraded where it can be written (the migrations run in one
    // transaction, as a writer's open would), then read at the new version.
    if (!folder_writable(path_) || ::access(path_.c_str(), W_OK) != 0)
      fail("has schema version " + std::to_string(version) + ", older than this program's " +
           std::to_string(latest_schema_version()) +
           ", and cannot be upgraded here (the file or its folder is read-only); copy it where it "
           "can be written and run any magellan command on it once");
    db_.reset();
    { Database upgrade(path_, OpenMode::kReadWrite, options); }
    open_read_only(options);
    opened_version_ = version;
    return;
  }
  verify(options);
  guarded("cannot set up the connection", [&] { db_->exec("PRAGMA foreign_keys = ON"); });
}

void Database::verify(const DatabaseOptions& options) {
  if (!options.verify_on_open) return;
  const std::string result = guarded("fails SQLite's quick_check", [&] {
    SQLite::Statement q(*db_, "PRAGMA quick_check(1)");
    return q.executeStep() ? q.getColumn(0).getString() : std::string("no answer");
  });
  if (result != "ok")
    fail("fails SQLite's quick_check (" + result + "); run `magellan db check` for details");
}

void Database::open_read_write(const DatabaseOptions& options) {
  guarded("cannot open for writing", [&] {
    db_ = std::make_unique<SQLite::Database>(path_, SQLite::OPEN_READWRITE | SQLite::OPEN_CREATE,
                                             options.busy_timeout_ms);
  });
  // Check before any pragma that writes (journal_mode): a refused file stays as it was.
  const int seen = guarded("cannot read the schema version", [&] { return read_user_version(); });
  if (seen == 0) {
    const int tables = guarded("cannot read the schema", [&] { return user_tables(*db_); });
    if (tables > 0)
      fail("holds " + std::to_string(tables) +
           " tables but no magellan schema (user_version 0); refusing to write into another "
           "program's database");
  }
  verify(options);
  guarded("cannot set up the connection", [&] {
    db_->exec("PRAGMA foreign_keys = ON");
    SQLite::Statement wal(*db_, "PRAGMA journal_mode = WAL");
    const std::string journal = wal.executeStep() ? wal.getColumn(0).getString() : "";
    if (journal != "wal")
      fail("cannot use the WAL journal (journal_mode stays '" + journal +
           "'); the file system may not support shared memory");
    db_->exec(options.synchronous_full ? "PRAGMA synchronous = FULL" : "PRAGMA synchronous = NORMAL");
  });
  guarded("cannot migrate the schema", [&] {
    SQLite::Transaction tx(*db_, SQLite::TransactionBehavior::IMMEDIATE);
    // Read again under the write lock: another program may have migrated meanwhile.
    opened_version_ = read_user_version();
    if (opened_version_ < latest_schema_version()) {
      apply_migrations(*db_, opened_version_);
      tx.commit();
    }
  });
}

Batch::Batch(Database& db) : db_(db) {
  db_.guarded("cannot begin a transaction", [&] {
    tx_ = std::make_unique<SQLite::Transaction>(db_.sql(), SQLite::TransactionBehavior::IMMEDIATE);
  });
}

void Batch::commit() {
  db_.guarded("cannot commit", [&] { tx_->commit(); });
}

ReadTransaction::ReadTransaction(Database& db) {
  db.guarded("cannot begin a read", [&] {
    tx_ = std::make_unique<SQLite::Transaction>(db.sql(), SQLite::TransactionBehavior::DEFERRED);
  });
}

Atomic::Atomic(Database& db) : db_(db) {
  db_.guarded("cannot begin a transaction", [&] {
    if (sqlite3_get_autocommit(db_.sql().getHandle()) != 0)
      tx_ = std::make_unique<SQLite::Transaction>(db_.sql(), SQLite::TransactionBehavior::IMMEDIATE);
    else
      db_.sql().exec("SAVEPOINT magellan_atomic");
  });
}

Atomic::~Atomic() {
  // An unfinished transaction rolls back in tx_'s destructor; a savepoint here.
  if (!done_ && !tx_) db_.sql().tryExec("ROLLBACK TO magellan_atomic; RELEASE magellan_atomic");
}

void Atomic::release() {
  db_.guarded("cannot commit", [&] {
    if (tx_)
      tx_->commit();
    else
      db_.sql().exec("RELEASE magellan_atomic");
  });
  done_ = true;
}

}  // namespace magellan::storage
