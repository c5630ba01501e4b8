// The bookkeeping of `magellan db check` shared by its file-level checks (checker.cpp) and its
// map checks (map_checks.cpp): items for the table, faults as sentences naming the file.
#pragma once

#include <SQLiteCpp/Database.h>
#include <SQLiteCpp/Statement.h>

#include <functional>
#include <string>

#include "storage/checker.hpp"

namespace magellan::storage::detail {

class Checker {
 public:
  Checker(CheckReport& report, const CheckOptions& options) : r_(report), opt_(options) {}

  void item(const std::string& check, bool ok, const std::string& detail) {
    r_.items.push_back({check, ok, detail});
  }
  void fault(const std::string& what) { r_.faults.push_back(r_.path + ": " + what); }

  // Runs one check; an SQLite error inside it (a damaged page) is a fault of that check.
  void run(const std::string& check, const std::function<void()>& body) {
    try {
      body();
    } catch (const std::exception& e) {
      item(check, false, "failed");
      fault(check + " failed: " + e.what());
    }
  }

  // Collects the rows of a query whose every row is a fault; returns the row count.
  int faults_from(SQLite::Database& db, const std::string& sql,
                  const std::function<std::string(SQLite::Statement&)>& describe) {
    SQLite::Statement q(db, sql);
    int n = 0;
    while (q.executeStep()) {
      if (n++ < opt_.max_messages_per_check) fault(describe(q));
    }
    if (n > opt_.max_messages_per_check)
      fault("... and " + std::to_string(n - opt_.max_messages_per_check) + " more like it");
    return n;
  }

  void counted(const std::string& check, int bad, const std::string& what_ok) {
    item(check, bad == 0, bad == 0 ? what_ok : std::to_string(bad) + " bad");
  }

  CheckReport& r_;
  const CheckOptions& opt_;
};

// The checks of the map's rows on an open database: references, grid checksums, row
// checksums, poses and transforms, unfinished teaching.
void check_map_rows(Checker& c, SQLite::Database& db);

}  // namespace magellan::storage::detail
