#include "storage/checker.hpp"

#include <SQLiteCpp/Database.h>
#include <SQLiteCpp/Statement.h>
#include <functional>
#include <memory>

#include "storage/database.hpp"
#include "storage/database_file.hpp"
#include "storage/grid_table.hpp"
#include "storage/migrations.hpp"

namespace magellan::storage {

namespace {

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
  c.run("integrity_check", [&] {
    std::vector<std::string> rows;
    SQLite::Statement q(db, "PRAGMA integrity_check(" +
                                std::to_string(c.opt_.max_messages_per_check) + ")");
    while (q.executeStep()) rows.push_back(q.getColumn(0).getString());
    // A sound file answers with the single row "ok"; otherwise each row is one problem.
    if (rows.size() == 1 && rows[0] == "ok") {
      c.item("integrity_check", true, "ok");
      return;
    }
    for (const std::string& row : rows) c.fault("integrity_check: " + row);
    c.item("integrity_check", false, std::to_string(rows.size()) + " problems");
  });
  c.run("foreign_key_check", [&] {
    c.counted("foreign_key_check",
              c.faults_from(db, "PRAGMA foreign_key_check", [](SQLite::Statement& q) {
                return "foreign_key_check: row " + q.getColumn(1).getString() + " of " +
                       q.getColumn(0).getString() + " refers to a missing row of " +
                       q.getColumn(2).getString();
              }),
              "ok");
  });
  c.run("rooms and places", [&] {
    const int bad = c.faults_from(
        db,
        "SELECT 'room ''' || r.name || ''' refers to grid ' || r.grid_id || "
        "CASE WHEN g.id IS NULL THEN ', which does not exist' ELSE ' of kind ' || g.kind END "
        "FROM rooms r LEFT JOIN grids g ON g.id = r.grid_id "
        "WHERE g.id IS NULL OR g.kind <> 'room' "
        "UNION ALL SELECT 'place ''' || p.name || ''' refers to grid ' || p.grid_id || "
        "CASE WHEN g.id IS NULL THEN ', which does not exist' ELSE ' of kind ' || g.kind END "
        "FROM places p LEFT JOIN grids g ON g.id = p.grid_id "
        "WHERE g.id IS NULL OR g.kind <> 'place' "
        "UNION ALL SELECT 'place ''' || p.name || ''' refers to room ' || p.room_id || "
        "', which does not exist' FROM places p LEFT JOIN rooms r ON r.id = p.room_id "
        "WHERE r.id IS NULL",
        [](SQLite::Statement& q) { return q.getColumn(0).getString(); });
    c.counted("rooms and places", bad, "ok");
  });
  c.run("links", [&] {
    const int bad = c.faults_from(
        db,
        "SELECT 'link ' || l.id || ' refers to place ' || "
        "CASE WHEN a.id IS NULL THEN l.from_place ELSE l.to_place END || ', which does not exist' "
        "FROM links l LEFT JOIN places a ON a.id = l.from_place "
        "LEFT JOIN places b ON b.id = l.to_place WHERE a.id IS NULL OR b.id IS NULL "
        "UNION ALL SELECT 'link event ' || e.id || ' refers to link ' || e.link_id || "
        "', which does not exist' FROM link_events e LEFT JOIN links l ON l.id = e.link_id "
        "WHERE l.id IS NULL",
        [](SQLite::Statement& q) { return q.getColumn(0).getString(); });
    c.counted("links", bad, "ok");
  });
  c.run("place similarity", [&] {
    // Constraints hold each row in range; what they cannot: at most the 8 kept per place,
    // ranks 0.. without gaps and in score order, finite transforms.
    const int bad = c.faults_from(
        db,
        "SELECT 'place ''' || p.name || ''' has ' || count(*) || ' similarity rows, more than the 8 kept' "
        "FROM place_similarity s JOIN places p ON p.id = s.place_id GROUP BY s.place_id HAVING count(*) > 8 "
        "UNION ALL SELECT 'place ''' || p.name || ''': similarity ranks are not 0 to ' || (count(*) - 1) "
        "FROM place_similarity s JOIN places p ON p.id = s.place_id GROUP BY s.place_id "
        "HAVING max(s.rank) <> count(*) - 1 "
        "UNION ALL SELECT 'similarity of ''' || p.name || ''' to ''' || o.name || ''': ranked above a "
        "more alike place' FROM place_similarity s JOIN places p ON p.id = s.place_id "
        "JOIN places o ON o.id = s.other_id WHERE EXISTS (SELECT 1 FROM place_similarity t "
        "WHERE t.place_id = s.place_id AND t.rank < s.rank AND t.score < s.score) "
        "UNION ALL SELECT 'similarity of ''' || p.name || ''' to ''' || o.name || ''': the transform is "
        "not a finite pose within the grid' FROM place_similarity s JOIN places p ON p.id = s.place_id "
        "JOIN places o ON o.id = s.other_id WHERE NOT (abs(s.x_m) <= 1000 AND abs(s.y_m) <= 1000)",
        [](SQLite::Statement& q) { return q.getColumn(0).getString(); });
    c.counted("place similarity", bad, "ok");
  });
  c.run("grid checksums", [&] {
    SQLite::Statement q(db,
                        "SELECT g.id, o.owner, g.encoding, g.version, g.width, g.height, g.data, "
                        "g.checksum FROM grids g JOIN grid_owners o ON o.grid_id = g.id ORDER BY g.id");
    int grids = 0, bad = 0;
    while (q.executeStep()) {
      ++grids;
      const SQLite::Column blob = q.getColumn(6);
      const std::string problem = grid_blob_problem(
          q.getColumn(2).getString(), q.getColumn(3).getInt64(), q.getColumn(4).getInt(),
          q.getColumn(5).getInt(), static_cast<const std::uint8_t*>(blob.getBlob()),
          static_cast<std::size_t>(blob.getBytes()), q.getColumn(7).getInt64());
      if (!problem.empty()) {
        ++bad;
        c.fault("grid " + q.getColumn(0).getString() + " (" + q.getColumn(1).getString() +
                "): " + problem);
      }
    }
    c.item("grid checksums", bad == 0,
           bad == 0 ? std::to_string(grids) + " ok" : std::to_string(bad) + " of " +
                                                          std::to_string(grids) + " bad");
  });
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
  check_contents(c, db->sql());
  return report;
}

}  // namespace magellan::storage
