#include "storage/map_store.hpp"

#include <SQLiteCpp/Statement.h>
#include <cmath>

#include "storage/grid_table.hpp"
#include "storage/row_checksum.hpp"

namespace magellan::storage {

namespace {

std::string quoted(const std::string& kind, const std::string& name) {
  return kind + " '" + name + "'";
}

void check_name(Database& db, const std::string& kind, const std::string& name) {
  if (name.empty() || name.size() > kMaxNameLength)
    db.fail(kind + " name '" + name + "' must be 1 to " + std::to_string(kMaxNameLength) +
            " characters");
}

void check_pose(Database& db, const std::string& who, const hal::Pose2& p) {
  if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.theta) ||
      std::abs(p.theta) > hal::kPi || std::abs(p.x) > kMaxCoordinate_m ||
      std::abs(p.y) > kMaxCoordinate_m)
    db.fail(who + ": pose must be finite, within +-" + std::to_string(static_cast<int>(kMaxCoordinate_m)) +
            " m, with theta in [-pi, pi]");
}

void check_kind(Database& db, const std::string& who, const GridRecord& g, const char* kind) {
  if (g.kind != kind)
    db.fail(who + ": grid kind '" + g.kind + "', expected '" + kind + "'");
}

// The integer a `... WHERE name = ?` query selects, or 0 when no row matches.
std::int64_t select_id(Database& db, const char* sql, const std::string& name) {
  SQLite::Statement q(db.sql(), sql);
  q.bind(1, name);
  return q.executeStep() ? q.getColumn(0).getInt64() : 0;
}

void delete_grid(Database& db, std::int64_t id) {
  SQLite::Statement q(db.sql(), "DELETE FROM grids WHERE id = ?");
  q.bind(1, id);
  q.exec();
}

}  // namespace

bool MapStore::has_map() {
  return db_.guarded("cannot read the rooms", [&] {
    SQLite::Statement q(db_.sql(), "SELECT EXISTS (SELECT 1 FROM rooms)");
    q.executeStep();
    return q.getColumn(0).getInt() != 0;
  });
}

std::int64_t MapStore::room_id(const std::string& name) {
  const std::int64_t id = db_.guarded("cannot read the rooms", [&] {
    return select_id(db_, "SELECT id FROM rooms WHERE name = ?", name);
  });
  if (id == 0) db_.fail("no room named '" + name + "'");
  return id;
}

void MapStore::write_room(const RoomRecord& room) {
  check_name(db_, "room", room.name);
  const std::string who = quoted("room", room.name);
  check_kind(db_, who, room.grid, "room");
  Atomic atomic(db_);
  const std::int64_t grid = insert_grid(db_, room.grid, who);
  db_.guarded("cannot write " + who, [&] {
    const std::int64_t old = select_id(db_, "SELECT grid_id FROM rooms WHERE name = ?", room.name);
    SQLite::Statement q(db_.sql(),
                        "INSERT INTO rooms (name, grid_id, frame, row_checksum) VALUES (?, ?, ?, ?) "
                        "ON CONFLICT (name) DO UPDATE SET grid_id = excluded.grid_id, "
                        "frame = excluded.frame, row_checksum = excluded.row_checksum");
    const std::string frame = room.frame.empty() ? "room/" + room.name : room.frame;
    q.bind(1, room.name);
    q.bind(2, grid);
    q.bind(3, frame);
    q.bind(4, room_row_checksum(room.name, frame, grid));
    q.exec();
    if (old != 0) delete_grid(db_, old);
  });
  atomic.release();
}

std::optional<RoomRecord> MapStore::read_room(const std::string& name) {
  RoomRecord r;
  std::int64_t grid = 0;
  const bool found = db_.guarded("cannot read " + quoted("room", name), [&] {
    SQLite::Statement q(db_.sql(), "SELECT grid_id, frame FROM rooms WHERE name = ?");
    q.bind(1, name);
    if (!q.executeStep()) return false;
    grid = q.getColumn(0).getInt64();
    r.frame = q.getColumn(1).getString();
    return true;
  });
  if (!found) return std::nullopt;
  r.name = name;
  r.grid = read_grid(db_, grid, quoted("room", name));
  return r;
}

std::vector<std::string> MapStore::room_names() {
  return db_.guarded("cannot read the rooms", [&] {
    std::vector<std::string> names;
    SQLite::Statement q(db_.sql(), "SELECT name FROM rooms ORDER BY name");
    while (q.executeStep()) names.push_back(q.getColumn(0).getString());
    return names;
  });
}

void MapStore::write_place(const PlaceRecord& place) {
  check_name(db_, "place", place.name);
  const std::string who = quoted("place", place.name);
  check_kind(db_, who, place.grid, "place");
  check_pose(db_, who, place.pose_in_room);
  Atomic atomic(db_);
  const std::int64_t room = room_id(place.room);
  const std::int64_t grid = insert_grid(db_, place.grid, who);
  db_.guarded("cannot write " + who, [&] {
    const std::int64_t old = select_id(db_, "SELECT grid_id FROM places WHERE name = ?", place.name);
    SQLite::Statement q(db_.sql(),
                        "INSERT INTO places (name, room_id, x_m, y_m, theta_rad, grid_id, row_checksum) "
                        "VALUES (?, ?, ?, ?, ?, ?, ?) ON CONFLICT (name) DO UPDATE SET "
                        "room_id = excluded.room_id, x_m = excluded.x_m, y_m = excluded.y_m, "
                        "theta_rad = excluded.theta_rad, grid_id = excluded.grid_id, "
                        "row_checksum = excluded.row_checksum");
    q.bind(1, place.name);
    q.bind(2, room);
    q.bind(3, place.pose_in_room.x);
    q.bind(4, place.pose_in_room.y);
    q.bind(5, place.pose_in_room.theta);
    q.bind(6, grid);
    q.bind(7, place_row_checksum(place.name, room, place.pose_in_room, grid));
    q.exec();
    if (old != 0) delete_grid(db_, old);
  });
  atomic.release();
}

bool MapStore::remove_place(const std::string& name) {
  Atomic atomic(db_);
  const bool removed = db_.guarded("cannot remove " + quoted("place", name), [&] {
    const std::int64_t grid = select_id(db_, "SELECT grid_id FROM places WHERE name = ?", name);
    if (grid == 0) return false;
    SQLite::Statement q(db_.sql(), "DELETE FROM places WHERE name = ?");
    q.bind(1, name);
    q.exec();
    delete_grid(db_, grid);  // after the place: places.grid_id references it
    return true;
  });
  atomic.release();
  return removed;
}

std::optional<PlaceRecord> MapStore::read_place(const std::string& name) {
  PlaceRecord p;
  std::int64_t grid = 0;
  const bool found = db_.guarded("cannot read " + quoted("place", name), [&] {
    SQLite::Statement q(db_.sql(),
                        "SELECT r.name, p.x_m, p.y_m, p.theta_rad, p.grid_id FROM places p "
                        "JOIN rooms r ON r.id = p.room_id WHERE p.name = ?");
    q.bind(1, name);
    if (!q.executeStep()) return false;
    p.room = q.getColumn(0).getString();
    p.pose_in_room = {q.getColumn(1).getDouble(), q.getColumn(2).getDouble(),
                      q.getColumn(3).getDouble()};
    grid = q.getColumn(4).getInt64();
    return true;
  });
  if (!found) return std::nullopt;
  p.name = name;
  p.grid = read_grid(db_, grid, quoted("place", name));
  return p;
}

std::vector<std::string> MapStore::place_names(const std::string& room) {
  return db_.guarded("cannot read the places", [&] {
    std::vector<std::string> names;
    SQLite::Statement q(db_.sql(),
                        "SELECT p.name FROM places p JOIN rooms r ON r.id = p.room_id "
                        "WHERE ?1 = '' OR r.name = ?1 ORDER BY p.name");
    q.bind(1, room);
    while (q.executeStep()) names.push_back(q.getColumn(0).getString());
    return names;
  });
}

void MapStore::write_transform(const RoomTransform& t) {
  const std::string who = "transform '" + t.from + "' -> '" + t.to + "'";
  check_pose(db_, who, t.from_to);
  if (t.from == t.to) db_.fail(who + ": a room needs no transform to itself");
  Atomic atomic(db_);
  const std::int64_t from = room_id(t.from), to = room_id(t.to);
  db_.guarded("cannot write " + who, [&] {
    SQLite::Statement q(db_.sql(),
                        "INSERT INTO room_transforms (from_room, to_room, x_m, y_m, theta_rad, "
                        "row_checksum) VALUES (?, ?, ?, ?, ?, ?) ON CONFLICT (from_room, to_room) "
                        "DO UPDATE SET x_m = excluded.x_m, y_m = excluded.y_m, "
                        "theta_rad = excluded.theta_rad, row_checksum = excluded.row_checksum");
    q.bind(1, from);
    q.bind(2, to);
    q.bind(3, t.from_to.x);
    q.bind(4, t.from_to.y);
    q.bind(5, t.from_to.theta);
    q.bind(6, transform_row_checksum(from, to, t.from_to));
    q.exec();
  });
  atomic.release();
}

std::optional<RoomTransform> MapStore::read_transform(const std::string& from,
                                                      const std::string& to) {
  const std::vector<RoomTransform> all = read_transforms();
  for (const RoomTransform& t : all)
    if (t.from == from && t.to == to) return t;
  for (const RoomTransform& t : all)
    if (t.from == to && t.to == from) return RoomTransform{from, to, t.from_to.inverse()};
  return std::nullopt;
}

std::vector<RoomTransform> MapStore::read_transforms() {
  return db_.guarded("cannot read the room transforms", [&] {
    std::vector<RoomTransform> out;
    SQLite::Statement q(db_.sql(),
                        "SELECT a.name, b.name, t.x_m, t.y_m, t.theta_rad FROM room_transforms t "
                        "JOIN rooms a ON a.id = t.from_room JOIN rooms b ON b.id = t.to_room "
                        "ORDER BY a.name, b.name");
    while (q.executeStep())
      out.push_back({q.getColumn(0).getString(), q.getColumn(1).getString(),
                     {q.getColumn(2).getDouble(), q.getColumn(3).getDouble(),
                      q.getColumn(4).getDouble()}});
    return out;
  });
}

MapRecord MapStore::read_all() {
  MapRecord m;
  for (const std::string& name : room_names()) m.rooms.push_back(*read_room(name));
  for (const std::string& name : place_names()) m.places.push_back(*read_place(name));
  m.transforms = read_transforms();
  return m;
}

std::int64_t MapStore::generation() {
  return db_.guarded("cannot read the map's generation", [&] {
    SQLite::Statement q(db_.sql(), "SELECT generation FROM map_state WHERE id = 1");
    if (!q.executeStep()) db_.fail("the map_state row is missing (a damaged schema)");
    return q.getColumn(0).getInt64();
  });
}

bool MapStore::teaching_unfinished() {
  return db_.guarded("cannot read the map's state", [&] {
    SQLite::Statement q(db_.sql(), "SELECT teaching FROM map_state WHERE id = 1");
    if (!q.executeStep()) db_.fail("the map_state row is missing (a damaged schema)");
    return q.getColumn(0).getInt() != 0;
  });
}

void MapStore::set_teaching_unfinished(bool unfinished) {
  db_.guarded("cannot write the map's state", [&] {
    SQLite::Statement q(db_.sql(), "UPDATE map_state SET teaching = ? WHERE id = 1");
    q.bind(1, unfinished ? 1 : 0);
    q.exec();
  });
}

void MapStore::replace_all(const MapRecord& map) {
  Atomic atomic(db_);
  db_.guarded("cannot remove the old map", [&] {
    // Children first, so no foreign key is ever left dangling inside the transaction.
    db_.sql().exec(
        "DELETE FROM links; DELETE FROM room_transforms; DELETE FROM places; "
        "DELETE FROM rooms; DELETE FROM grids;");
  });
  for (const RoomRecord& r : map.rooms) write_room(r);
  for (const PlaceRecord& p : map.places) write_place(p);
  for (const RoomTransform& t : map.transforms) write_transform(t);
  atomic.release();
}

}  // namespace magellan::storage
