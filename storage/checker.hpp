// `magellan db check`: everything that can be wrong with a database file, found without
// writing to it (docs/storage.md). File-level faults (missing, empty, not SQLite,
// truncated, newer schema) end the check early; otherwise every check below runs.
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

}  // namespace magellan::storage
