#include "storage/checker.hpp"

#include <SQLiteCpp/Database.h>
#include <SQLiteCpp/Statement.h>
#include <functional>
#include <memory>

#include "storage/checker_detail.hpp"
#include "storage/database.hpp"
#include "storage/database_file.hpp"
#include "storage/migrations.hpp"

namespace magellan::storage {

namespace {

using detail::Checker;

// Header-level judgement; false when the check cannot go on.
bool check_file(Checker& c, const std::string& path) {
  const DatabaseFile f = inspect_database_file(path);
  using Kind = DatabaseFile::Kind;
  if (f.kind != Kind::kSqlite) {
    c.item("file", false, f.kind == Kind::kMissing ? "missing" : "bad");
    c.fault(f.problem);
    return false;
  }
  c.item("file", true, std::to_string(f.size_bytes) + " bytes" + (f.has_wal ? " + WAL" : ""));
  return true;
}

void check_contents(Checker& c, SQLite::Database& db) {
  detail::check_map_rows(c, db);
  c.run("contents", [&] {
    SQLite::Statement q(db,
                        "SELECT (SELECT count(*) FROM rooms), (SELECT count(*) FROM places), "
                        "(SELECT count(*) FROM links), (SELECT count(*) FROM link_events), "
                        "(SELECT count(*) FROM runs), (SELECT count(*) FROM place_similarity)");
    q.executeStep();
    c.item("contents", true,
           q.getColumn(0).getString() + " rooms, " + q.getColumn(1).getString() + " places, " +
               q.getColumn(2).getString() + " links, " + q.getColumn(3).getString() +
               " link events, " + q.getColumn(4).getString() + " runs, " +
               q.getColumn(5).getString() + " place comparisons");
  });
}

}  // namespace

CheckReport check_database(const std::string& path, const CheckOptions& options) {
  CheckReport report;
  report.path = path;
  Checker c(report, options);
  if (!check_file(c, path)) return report;
  // Database refuses what it does not understand (no schema, newer, older) with a message
  // naming the file; SQLite's own complaints about the file come through it too.
  std::unique_ptr<Database> db;
  try {
    DatabaseOptions options;
    options.verify_on_open = false;  // the checks below report damage in detail
    db = std::make_unique<Database>(path, OpenMode::kReadOnly, options);
  } catch (const std::exception& e) {
    c.item("schema", false, "refused");
    report.faults.push_back(e.what());
    return report;
  }
  c.item("schema", true,
         std::to_string(db->opened_version()) + " (this program: " +
             std::to_string(latest_schema_version()) + ")");
  // One snapshot for every check, as a loader sees the file.
  try {
    ReadTransaction read(*db);
    check_contents(c, db->sql());
  } catch (const std::exception& e) {
    report.faults.push_back(e.what());
  }
  return report;
}

}  // namespace magellan::storage
