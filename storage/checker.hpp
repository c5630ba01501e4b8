// `magellan db check`: everything that can be wrong with a database file, found without
// writing to it (docs/storage.md). File-level faults (missing, empty, not SQLite,
// truncated, newer schema) end the check early; otherwise every check below runs. Loading a
// map runs the same map checks (check_map), so what db check calls damaged is never used.
#pragma once

#include <string>
#include <vector>

namespace magellan::storage {

struct CheckItem {
  std::string check;   // what was checked ("integrity_check", "grid checksums", ...)
  bool ok = true;      // false: a fault
  std::string detail;  // a short result for the table ("ok", "2 bad", "1 (this program: 1)")
};

struct CheckReport {
  std::string path;
  std::vector<CheckItem> items;
  // Each fault as a full sentence naming the file, e.g. "a.db: grid 7 (place 'lab'):
  // checksum mismatch ...".
  std::vector<std::string> faults;

  bool ok() const { return faults.empty(); }
};

struct CheckOptions {
  int max_messages_per_check = 10;  // integrity_check / foreign_key_check lines kept per check
};

// Never throws for a bad file: every problem, including one SQLite reports, becomes a fault.
CheckReport check_database(const std::string& path, const CheckOptions& options = {});

class Database;

// The map checks of check_database (SQLite's integrity_check, references, grid checksums,
// row checksums, poses and transforms, unfinished teaching) on an open database, in the
// caller's transaction. Faults read exactly as check_database reports them.
CheckReport check_map(Database& db, const CheckOptions& options = {});

// Throws StorageError with the first fault check_map finds, so a map db check calls damaged
// is never used ("... the stored map is damaged and was not used: grid 7 (place 'lab'):
// checksum mismatch ...").
void require_sound_map(Database& db);

}  // namespace magellan::storage
