// The schema as an ordered list of migrations: migrations()[i] takes a database from
// PRAGMA user_version i to i + 1. A new schema version is one more entry at the end; entries
// already released are never edited, because databases in the field were built from them.
#pragma once

#include <vector>

namespace SQLite {
class Database;
}

namespace magellan::storage {

struct Migration {
  const char* summary;  // one line for logs and `db check`
  const char* sql;      // statements run inside the opening transaction
  // Run after sql in the same transaction, for what SQL cannot compute (checksums of the
  // rows already there); nullptr when there is nothing to do.
  void (*after)(SQLite::Database& db) = nullptr;
};

const std::vector<Migration>& migrations();

// The schema version this program writes: the number of migrations.
int latest_schema_version();

// Runs migrations [from_version, latest) and sets user_version and application_id. The caller
// holds the transaction, so a failure anywhere leaves the file as it was.
void apply_migrations(SQLite::Database& db, int from_version);

}  // namespace magellan::storage
