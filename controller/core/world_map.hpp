// What the robot was taught (paper 2.2.2): one room grid per room (centred on the room frame),
// place grids with their poses in their room's frame, the rigid transforms between adjacent
// rooms, and the directed links of the place network. Every slot is reserved at construction;
// adding beyond a capacity is refused with a reason, never grown.
#pragma once

#include <cstdint>
#include <optional>
#include <string_view>
#include <vector>

#include "controller/core/fixed_string.hpp"
#include "controller/grid/evidence_grid.hpp"
#include "controller/match/pooled_grid.hpp"
#include "hal/geometry.hpp"

namespace magellan::controller::core {

struct Room {
  Name name;
  grid::EvidenceGrid grid;  // centred on the room frame's origin, axes along the frame's
  int viewpoints = 0;       // sweeps fused into the grid since start-up
  bool mapped = false;      // the grid holds a map: swept here, or loaded from storage
};

struct Place {
  Name name;
  int room = -1;             // index into rooms
  hal::Pose2 pose_in_room;   // centre and heading of the place grid in the room frame
  grid::EvidenceGrid grid;   // centred on the place, axes along its heading
  match::PooledGrid pooled;  // the grid as max-pooled bit planes for global search
};

struct RoomTransform {
  int from = -1;
  int to = -1;
  hal::Pose2 from_to;  // maps coordinates in `from`'s frame to `to`'s frame
};

struct Link {
  int from = -1;  // place indices
  int to = -1;
  double confidence = 0.5;  // (0, 1]
  int successes = 0;
  int failures = 0;
};

class WorldMap {
 public:
  // Capacities as in ControllerOptions; pooled_block is the top pooled block the global
  // search needs (GlobalSearch::required_block).
  WorldMap(int max_rooms, int max_places, int max_links,
           const grid::EvidenceGridOptions& grid_options, int pooled_block);
  WorldMap(const WorldMap&) = delete;
  WorldMap& operator=(const WorldMap&) = delete;

  // Returns the index, or -1 with *why set when full, the name is empty or too long, or the
  // room is unknown. Existing names return their index (rooms) or are refused (places).
  int add_room(std::string_view name, const char** why);
  int add_place(std::string_view name, int room, const hal::Pose2& pose_in_room, const char** why);
  bool set_room_transform(int from, int to, const hal::Pose2& from_to, const char** why);
  int add_link(int from, int to, double confidence, const char** why);

  // Rebuilds a place's pooled planes after its grid changed.
  void place_grid_changed(int place) { places_[place].pooled.prepare(places_[place].grid); }

  int room_count() const { return room_count_; }
  int place_count() const { return place_count_; }
  int link_count() const { return link_count_; }
  int find_room(std::string_view name) const;
  int find_place(std::string_view name) const;
  int find_link(int from, int to) const;
  Room& room(int i) { return rooms_[i]; }
  const Room& room(int i) const { return rooms_[i]; }
  Place& place(int i) { return places_[i]; }
  const Place& place(int i) const { return places_[i]; }
  Link& link(int i) { return links_[i]; }
  const Link& link(int i) const { return links_[i]; }
  // The transform from room a's frame into room b's, if known (either direction stored).
  std::optional<hal::Pose2> room_transform(int a, int b) const;

  // Hash of names, poses, links and grid contents.
  std::uint64_t state_hash() const;

 private:
  std::vector<Room> rooms_;
  std::vector<Place> places_;
  std::vector<RoomTransform> transforms_;
  std::vector<Link> links_;
  int room_count_ = 0;
  int place_count_ = 0;
  int transform_count_ = 0;
  int link_count_ = 0;
};

}  // namespace magellan::controller::core
