// The taught map (docs/storage.md): rooms with their grids and frames, the transforms
// between adjacent rooms, and places with their poses and grids. Every write is atomic on its
// own and joins an open Batch.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "storage/database.hpp"
#include "storage/records.hpp"

namespace magellan::storage {

// Everything MapStore holds, in name order.
struct MapRecord {
  std::vector<RoomRecord> rooms;
  std::vector<PlaceRecord> places;
  std::vector<RoomTransform> transforms;

  bool operator==(const MapRecord&) const = default;
};

class MapStore {
 public:
  explicit MapStore(Database& db) : db_(db) {}  // borrows db

  // True when at least one room is stored (a map was taught).
  bool has_map();

  // Adds the room, or replaces the grid and frame of the room of that name.
  void write_room(const RoomRecord& room);
  std::optional<RoomRecord> read_room(const std::string& name);
  std::vector<std::string> room_names();

  // Adds the place, or replaces the room, pose and grid of the place of that name. The room
  // must exist.
  void write_place(const PlaceRecord& place);
  std::optional<PlaceRecord> read_place(const std::string& name);
  // Place names in name order, of one room or (room empty) of all rooms.
  std::vector<std::string> place_names(const std::string& room = "");

  // Removes the place with its grid and every link from or to it with their history (the
  // schema cascades); recognition results keep their rows with the place NULL. False when
  // there was no such place.
  bool remove_place(const std::string& name);

  // Adds or replaces the transform from -> to. Both rooms must exist.
  void write_transform(const RoomTransform& transform);
  // The stored transform from -> to, or the inverse of a stored to -> from.
  std::optional<RoomTransform> read_transform(const std::string& from, const std::string& to);

  MapRecord read_all();

  // The map's generation (schema version 2): every change of a room, place, transform or grid
  // advances it, whoever makes it. A writer that loaded the map compares it before writing
  // back (host::save_room_grids), so two writers never interleave silently.
  std::int64_t generation();
  // True while a teach stores a new map grid by grid and has not finished (a kill leaves it
  // set): such a map is not whole, and loading it is refused.
  bool teaching_unfinished();
  void set_teaching_unfinished(bool unfinished);

  // `--replace`: removes every room, place, grid and transform, and every link with its
  // history (links join places that no longer exist), then writes map; all in one step.
  // Runs and recognition results stay (their place references become NULL).
  void replace_all(const MapRecord& map);

 private:
  std::int64_t room_id(const std::string& name);  // throws when missing
  std::vector<RoomTransform> read_transforms();

  Database& db_;
};

}  // namespace magellan::storage
