// The map checks of `magellan db check`, which loading a map runs too (check_map): SQLite's
// integrity_check, every reference, every grid blob, every row's checksum, every stored pose
// and transform, and whether the map was taught to the end.
#include <cmath>
#include <map>
#include <utility>

#include "hal/io/text_format.hpp"
#include "storage/checker_detail.hpp"
#include "storage/database.hpp"
#include "storage/grid_table.hpp"
#include "storage/records.hpp"
#include "storage/row_checksum.hpp"

namespace magellan::storage {

namespace detail {

namespace {

using hal::io::short_number;

hal::Pose2 pose_at(SQLite::Statement& q, int first) {
  return {q.getColumn(first).getDouble(), q.getColumn(first + 1).getDouble(),
          q.getColumn(first + 2).getDouble()};
}

std::string pose_text(const hal::Pose2& p) {
  std::string s = "(";  // appended: GCC 12 warns falsely on "(" + string (bug 105329)
  s += short_number(p.x) + " m, ";
  s += short_number(p.y) + " m, ";
  s += short_number(p.theta) + " rad)";
  return s;
}

// What is wrong with a stored pose, empty when nothing is.
std::string pose_problem(const hal::Pose2& p) {
  if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.theta))
    return "pose " + pose_text(p) + " is not finite";
  if (std::abs(p.x) > kMaxCoordinate_m || std::abs(p.y) > kMaxCoordinate_m)
    return "pose " + pose_text(p) + " is out of range: coordinates are within +-" +
           short_number(kMaxCoordinate_m) + " m";
  if (std::abs(p.theta) > hal::kPi) return "pose " + pose_text(p) + " has a heading outside [-pi, pi]";
  return {};
}

void check_references(Checker& c, SQLite::Database& db) {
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
}

void check_grid_blobs(Checker& c, SQLite::Database& db) {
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
      c.fault("grid " + q.getColumn(0).getString() + " (" + q.getColumn(1).getString() + "): " + problem);
    }
  }
  c.item("grid checksums", bad == 0,
         bad == 0 ? std::to_string(grids) + " ok"
                  : std::to_string(bad) + " of " + std::to_string(grids) + " bad");
}

// One kind of row checked against its row checksum: the query's columns are the owner's
// description, the stored checksum, then what checksum_of reads.
template <typename F>
int row_checksum_faults(Checker& c, SQLite::Database& db, const char* sql, F checksum_of) {
  SQLite::Statement q(db, sql);
  int bad = 0;
  while (q.executeStep()) {
    const std::string who = q.getColumn(0).getString();
    if (q.getColumn(1).isNull()) {
      ++bad;
      c.fault(who + " has no row checksum (written outside magellan?)");
    } else if (q.getColumn(1).getInt64() != checksum_of(q)) {
      ++bad;
      c.fault(who + ": row checksum mismatch: a field of the row was changed or damaged");
    }
  }
  return bad;
}

void check_row_checksums(Checker& c, SQLite::Database& db) {
  int bad = row_checksum_faults(
      c, db,
      "SELECT 'grid ' || g.id || ' (' || o.owner || ')', g.row_checksum, g.kind, g.resolution_m, "
      "g.origin_x_m, g.origin_y_m, g.origin_theta_rad, g.prior FROM grids g "
      "JOIN grid_owners o ON o.grid_id = g.id ORDER BY g.id",
      [](SQLite::Statement& q) {
        return grid_row_checksum(q.getColumn(2).getString(), q.getColumn(3).getDouble(), pose_at(q, 4),
                                 q.getColumn(7).getDouble());
      });
  bad += row_checksum_faults(
      c, db, "SELECT 'room ''' || name || '''', row_checksum, name, frame, grid_id FROM rooms ORDER BY name",
      [](SQLite::Statement& q) {
        return room_row_checksum(q.getColumn(2).getString(), q.getColumn(3).getString(),
                                 q.getColumn(4).getInt64());
      });
  bad += row_checksum_faults(
      c, db,
      "SELECT 'place ''' || name || '''', row_checksum, name, room_id, x_m, y_m, theta_rad, grid_id "
      "FROM places ORDER BY name",
      [](SQLite::Statement& q) {
        return place_row_checksum(q.getColumn(2).getString(), q.getColumn(3).getInt64(), pose_at(q, 4),
                                  q.getColumn(7).getInt64());
      });
  bad += row_checksum_faults(
      c, db,
      "SELECT 'transform ''' || COALESCE(a.name, t.from_room) || ''' -> ''' || "
      "COALESCE(b.name, t.to_room) || '''', t.row_checksum, t.from_room, t.to_room, t.x_m, t.y_m, "
      "t.theta_rad FROM room_transforms t LEFT JOIN rooms a ON a.id = t.from_room "
      "LEFT JOIN rooms b ON b.id = t.to_room ORDER BY t.from_room, t.to_room",
      [](SQLite::Statement& q) {
        return transform_row_checksum(q.getColumn(2).getInt64(), q.getColumn(3).getInt64(), pose_at(q, 4));
      });
  c.counted("row checksums", bad, "ok");
}

// Places and grid origins: finite and in range; grid cells of a sane size.
int check_place_and_grid_poses(Checker& c, SQLite::Database& db) {
  int bad = 0;
  SQLite::Statement places(db, "SELECT name, x_m, y_m, theta_rad FROM places ORDER BY name");
  while (places.executeStep())
    if (const std::string p = pose_problem(pose_at(places, 1)); !p.empty()) {
      ++bad;
      c.fault("place '" + places.getColumn(0).getString() + "': " + p);
    }
  SQLite::Statement grids(db,
                          "SELECT g.id, o.owner, g.origin_x_m, g.origin_y_m, g.origin_theta_rad, "
                          "g.resolution_m FROM grids g JOIN grid_owners o ON o.grid_id = g.id ORDER BY g.id");
  while (grids.executeStep()) {
    const std::string who =
        "grid " + grids.getColumn(0).getString() + " (" + grids.getColumn(1).getString() + ")";
    const double res = grids.getColumn(5).getDouble();
    std::string p = pose_problem(pose_at(grids, 2));
    if (!p.empty()) p = "origin " + p;
    if (p.empty() && !(res > 0.0 && res <= kMaxResolution_m))
      p = "resolution " + short_number(res) + " m is outside (0, " + short_number(kMaxResolution_m) + "] m";
    if (!p.empty()) {
      ++bad;
      c.fault(who + ": " + p);
    }
  }
  return bad;
}

struct StoredTransform {
  hal::Pose2 from_to;
  double reach = 0.0;  // the two rooms' grids' half diagonals added, m
};

// Transforms: finite and in range; a -> b and b -> a inverse; the two rooms' grids overlap
// (adjacent rooms share a doorway, which lies in both grids).
int check_transforms(Checker& c, SQLite::Database& db) {
  SQLite::Statement q(db,
                      "SELECT a.name, b.name, t.x_m, t.y_m, t.theta_rad, "
                      "0.5 * sqrt(ga.width * ga.width + ga.height * ga.height) * ga.resolution_m + "
                      "0.5 * sqrt(gb.width * gb.width + gb.height * gb.height) * gb.resolution_m "
                      "FROM room_transforms t JOIN rooms a ON a.id = t.from_room "
                      "JOIN rooms b ON b.id = t.to_room JOIN grids ga ON ga.id = a.grid_id "
                      "JOIN grids gb ON gb.id = b.grid_id ORDER BY a.name, b.name");
  std::map<std::pair<std::string, std::string>, StoredTransform> all;
  int bad = 0;
  while (q.executeStep()) {
    const std::string from = q.getColumn(0).getString(), to = q.getColumn(1).getString();
    const StoredTransform t{pose_at(q, 2), q.getColumn(5).getDouble()};
    std::string p = pose_problem(t.from_to);
    const double apart = std::hypot(t.from_to.x, t.from_to.y);
    if (p.empty() && apart > t.reach)
      p = "puts the rooms' grid centres " + short_number(apart) + " m apart, farther than the two "
          "grids reach (" + short_number(t.reach) + " m); adjacent rooms' grids overlap at their doorway";
    if (!p.empty()) {
      ++bad;
      c.fault("transform '" + from + "' -> '" + to + "': " + p);
    }
    all[{from, to}] = t;
  }
  for (const auto& [key, t] : all) {
    const auto back = all.find({key.second, key.first});
    if (key.first > key.second || back == all.end()) continue;
    const hal::Pose2 round = t.from_to * back->second.from_to;
    if (std::hypot(round.x, round.y) > 1e-6 || std::abs(hal::wrap_angle(round.theta)) > 1e-6) {
      ++bad;
      c.fault("transforms '" + key.first + "' -> '" + key.second + "' and back are not inverse: "
              "together they move a point by " + pose_text(round));
    }
  }
  return bad;
}

}  // namespace

void check_map_rows(Checker& c, SQLite::Database& db) {
  // SQLite's own full check first: a map read through a damaged index is not to be trusted.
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
  check_references(c, db);
  c.run("grid checksums", [&] { check_grid_blobs(c, db); });
  c.run("row checksums", [&] { check_row_checksums(c, db); });
  c.run("poses and transforms", [&] {
    c.counted("poses and transforms", check_place_and_grid_poses(c, db) + check_transforms(c, db), "ok");
  });
  c.run("teaching", [&] {
    SQLite::Statement q(db, "SELECT teaching FROM map_state WHERE id = 1");
    const bool unfinished = q.executeStep() && q.getColumn(0).getInt() != 0;
    if (unfinished)
      c.fault("the map is unfinished: a teach was storing it grid by grid and did not finish (it "
              "was stopped or killed), so it is never loaded; `magellan teach` starts it over");
    c.item("teaching", !unfinished, unfinished ? "unfinished" : "finished");
  });
}

}  // namespace detail

CheckReport check_map(Database& db, const CheckOptions& options) {
  CheckReport report;
  report.path = db.path();
  detail::Checker c(report, options);
  detail::check_map_rows(c, db.sql());
  return report;
}

void require_sound_map(Database& db) {
  const CheckReport r = check_map(db);
  if (r.ok()) return;
  std::string what = "the stored map is damaged and was not used: " +
                     r.faults.front().substr(db.path().size() + 2);
  if (r.faults.size() > 1) what += " (and " + std::to_string(r.faults.size() - 1) + " more)";
  db.fail(what + "; `magellan db check --db " + db.path() + "` lists every fault");
}

}  // namespace magellan::storage
