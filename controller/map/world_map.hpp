// What the robot was taught (paper 2.2.2): one room grid per room (centred on the room frame),
// place grids with their poses in their room's frame, the rigid transforms between adjacent
// rooms, and the directed links of the place network. Every slot is reserved at construction;
// adding beyond a capacity is refused with a reason, never grown.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string_view>
#include <vector>

#include "controller/base/fixed_string.hpp"
#include "controller/base/ids.hpp"
#include "controller/grid/evidence_grid.hpp"
#include "controller/match/pooled_grid.hpp"
#include "hal/geometry.hpp"

namespace magellan::controller::map {

using base::LinkId;
using base::Name;
using base::PlaceId;
using base::RoomId;

struct Room {
  Name name;
  grid::EvidenceGrid grid;  // centred on the room frame's origin, axes along the frame's
  int viewpoints = 0;       // sweeps fused into the grid since start-up
  bool mapped = false;      // the grid holds a map: swept here, or loaded from storage
};

// How alike another place's grid is to this place's (paper 2.3's score, between the places
// themselves): this place's grid matched against `other`'s over 360 deg and the recognition
// window, as a recognition grid swept here would be.
struct Similarity {
  PlaceId other;
  int score = 0;       // best lattice score (three-state cells) against other's grid
  int self_score = 0;  // this grid against itself: every cell agrees
  int known = 0;       // known (swept) cells of this grid
  hal::Pose2 transform;  // this grid's frame in other's grid frame at that score

  // Cells of this grid that `other` contradicts or lacks at its best alignment, as a share
  // of this grid's known cells: 0 for a twin, near 1 for a place with nothing in common. A
  // recognition here can beat `other` by at most about self_score - score cells.
  double distinctness() const {
    return known > 0 ? static_cast<double>(self_score - score) / known : 1.0;
  }
};

// The places most alike to one place, most alike first.
inline constexpr int kSimilarPlacesKept = 8;

struct Place {
  Name name;
  RoomId room;
  hal::Pose2 pose_in_room;   // centre and heading of the place grid in the room frame
  grid::EvidenceGrid grid;   // centred on the place, axes along its heading
  match::PooledGrid pooled;  // the grid as max-pooled bit planes for global search
  // The kSimilarPlacesKept places most alike (most alike first), and whether every other
  // place has been compared: a place missing from a complete list is less alike than all of
  // them.
  std::array<Similarity, kSimilarPlacesKept> similar{};
  int similar_count = 0;
  bool similarity_complete = false;

  // This place's similarity to `other`, if it is among the kept ones.
  const Similarity* similarity_to(PlaceId other) const {
    for (int i = 0; i < similar_count; ++i)
      if (similar[i].other == other) return &similar[i];
    return nullptr;
  }
};

struct RoomTransform {
  RoomId from;
  RoomId to;
  hal::Pose2 from_to;  // maps coordinates in `from`'s frame to `to`'s frame
};

struct Link {
  PlaceId from;
  PlaceId to;
  double confidence = 0.5;  // (0, 1]
  int successes = 0;
  int failures = 0;
};

// Why the map refused an addition.
enum class Refusal : std::uint8_t {
  kNone,
  kNameMissing,
  kNameTooLong,
  kNameTaken,
  kUnknownRoom,
  kUnknownPlace,
  kSameRoom,
  kSamePlace,
  kBadConfidence,
  kRoomCapacity,
  kPlaceCapacity,
  kLinkCapacity,
  kTransformCapacity,
};
const char* to_string(Refusal r);

// Capacities of a map, reserved at construction.
struct MapCapacity {
  int rooms = 8;
  int places = 32;
  int links = 128;
};

class WorldMap {
 public:
  // Room grids take room_grid's geometry, place grids place_grid's; pooled_block is the top
  // pooled block the global search needs (GlobalSearch::required_block).
  WorldMap(const MapCapacity& capacity, const grid::EvidenceGridOptions& room_grid,
           const grid::EvidenceGridOptions& place_grid, int pooled_block);
  WorldMap(const WorldMap&) = delete;
  WorldMap& operator=(const WorldMap&) = delete;

  // Each returns the new (or, for rooms, the existing) id, or an invalid id with *why set.
  RoomId add_room(std::string_view name, Refusal* why);
  PlaceId add_place(std::string_view name, RoomId room, const hal::Pose2& pose_in_room, Refusal* why);
  bool set_room_transform(RoomId from, RoomId to, const hal::Pose2& from_to, Refusal* why);
  LinkId add_link(PlaceId from, PlaceId to, double confidence, Refusal* why);

  // Records how alike `other` is to `place` (keeping the most alike kSimilarPlacesKept), or
  // forgets every comparison with `other` (its grid changed), or clears a place's list.
  void set_similarity(PlaceId place, const Similarity& s);
  void forget_similarity(PlaceId other);
  void clear_similarity(PlaceId place);
  void set_similarity_complete(PlaceId place, bool complete) {
    places_[place.slot()].similarity_complete = complete;
  }

  // Rebuilds a place's pooled planes after its grid changed.
  void place_grid_changed(PlaceId place) {
    places_[place.slot()].pooled.prepare(places_[place.slot()].grid);
  }

  int room_count() const { return room_count_; }
  int place_count() const { return place_count_; }
  int link_count() const { return link_count_; }
  int transform_count() const { return transform_count_; }
  const MapCapacity& capacity() const { return capacity_; }
  RoomId find_room(std::string_view name) const;
  PlaceId find_place(std::string_view name) const;
  LinkId find_link(PlaceId from, PlaceId to) const;
  Room& room(RoomId i) { return rooms_[i.slot()]; }
  const Room& room(RoomId i) const { return rooms_[i.slot()]; }
  Place& place(PlaceId i) { return places_[i.slot()]; }
  const Place& place(PlaceId i) const { return places_[i.slot()]; }
  Link& link(LinkId i) { return links_[i.slot()]; }
  const Link& link(LinkId i) const { return links_[i.slot()]; }
  const RoomTransform& transform(int i) const { return transforms_[static_cast<std::size_t>(i)]; }
  // The transform from room a's frame into room b's, if known (either direction stored).
  std::optional<hal::Pose2> room_transform(RoomId a, RoomId b) const;
  // The same through any chain of stored transforms (rooms joined through others), the
  // shortest chain first; a room to itself is the identity.
  std::optional<hal::Pose2> transform_between(RoomId a, RoomId b) const;

  // Hash of names, poses, transforms, links and grid contents.
  std::uint64_t state_hash() const;

 private:
  MapCapacity capacity_;
  std::vector<Room> rooms_;
  std::vector<Place> places_;
  std::vector<RoomTransform> transforms_;
  std::vector<Link> links_;
  int room_count_ = 0;
  int place_count_ = 0;
  int transform_count_ = 0;
  int link_count_ = 0;
};

// Every id of a kind in teaching order, for range-for: `for (RoomId r : rooms(map))`.
template <typename Id>
struct Ids {
  struct Iter {
    int i;
    Id operator*() const { return Id(i); }
    Iter& operator++() {
      ++i;
      return *this;
    }
    bool operator!=(const Iter& o) const { return i != o.i; }
  };
  int count;
  Iter begin() const { return {0}; }
  Iter end() const { return {count}; }
};
inline Ids<RoomId> rooms(const WorldMap& m) { return {m.room_count()}; }
inline Ids<PlaceId> places(const WorldMap& m) { return {m.place_count()}; }
inline Ids<LinkId> links(const WorldMap& m) { return {m.link_count()}; }

}  // namespace magellan::controller::map
