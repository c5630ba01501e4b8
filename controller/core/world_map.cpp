#include "controller/core/world_map.hpp"

#include "hal/rng.hpp"

namespace magellan::controller::core {

WorldMap::WorldMap(int max_rooms, int max_places, int max_links,
                   const grid::EvidenceGridOptions& g, int pooled_block) {
  rooms_.reserve(static_cast<std::size_t>(max_rooms));
  for (int i = 0; i < max_rooms; ++i) rooms_.push_back(Room{Name{}, grid::EvidenceGrid(g), 0});
  places_.reserve(static_cast<std::size_t>(max_places));
  for (int i = 0; i < max_places; ++i)
    places_.push_back(Place{Name{}, -1, {}, grid::EvidenceGrid(g),
                            match::PooledGrid(match::PooledGridOptions{pooled_block}, g.width, g.height)});
  transforms_.resize(static_cast<std::size_t>(max_rooms * (max_rooms - 1) / 2 + 1));
  links_.resize(static_cast<std::size_t>(max_links));
}

int WorldMap::find_room(std::string_view name) const {
  for (int i = 0; i < room_count_; ++i)
    if (rooms_[i].name == name) return i;
  return -1;
}

int WorldMap::find_place(std::string_view name) const {
  for (int i = 0; i < place_count_; ++i)
    if (places_[i].name == name) return i;
  return -1;
}

int WorldMap::find_link(int from, int to) const {
  for (int i = 0; i < link_count_; ++i)
    if (links_[i].from == from && links_[i].to == to) return i;
  return -1;
}

int WorldMap::add_room(std::string_view name, const char** why) {
  if (name.empty() || !Name::fits(name)) {
    *why = "room name empty or too long";
    return -1;
  }
  if (const int i = find_room(name); i >= 0) return i;
  if (room_count_ == static_cast<int>(rooms_.size())) {
    *why = "room capacity (max_rooms) reached";
    return -1;
  }
  Room& r = rooms_[room_count_];
  r.name = Name(name);
  r.grid.clear();
  r.viewpoints = 0;
  r.mapped = false;
  return room_count_++;
}

int WorldMap::add_place(std::string_view name, int room, const hal::Pose2& pose, const char** why) {
  if (name.empty() || !Name::fits(name)) {
    *why = "place name empty or too long";
    return -1;
  }
  if (find_place(name) >= 0) {
    *why = "a place of that name exists";
    return -1;
  }
  if (room < 0 || room >= room_count_) {
    *why = "unknown room";
    return -1;
  }
  if (place_count_ == static_cast<int>(places_.size())) {
    *why = "place capacity (max_places) reached";
    return -1;
  }
  Place& p = places_[place_count_];
  p.name = Name(name);
  p.room = room;
  p.pose_in_room = pose;
  p.grid.clear();
  return place_count_++;
}

bool WorldMap::set_room_transform(int from, int to, const hal::Pose2& from_to, const char** why) {
  if (from < 0 || to < 0 || from >= room_count_ || to >= room_count_ || from == to) {
    *why = "room transform needs two different known rooms";
    return false;
  }
  for (int i = 0; i < transform_count_; ++i) {
    RoomTransform& t = transforms_[i];
    if ((t.from == from && t.to == to) || (t.from == to && t.to == from)) {
      t = RoomTransform{from, to, from_to};
      return true;
    }
  }
  if (transform_count_ == static_cast<int>(transforms_.size())) {
    *why = "room transform capacity reached";
    return false;
  }
  transforms_[transform_count_++] = RoomTransform{from, to, from_to};
  return true;
}

std::optional<hal::Pose2> WorldMap::room_transform(int a, int b) const {
  for (int i = 0; i < transform_count_; ++i) {
    const RoomTransform& t = transforms_[i];
    if (t.from == a && t.to == b) return t.from_to;
    if (t.from == b && t.to == a) return t.from_to.inverse();
  }
  return std::nullopt;
}

int WorldMap::add_link(int from, int to, double confidence, const char** why) {
  if (from < 0 || to < 0 || from >= place_count_ || to >= place_count_ || from == to) {
    *why = "a link needs two different known places";
    return -1;
  }
  if (!(confidence > 0.0 && confidence <= 1.0)) {
    *why = "link confidence must be in (0, 1]";
    return -1;
  }
  if (const int i = find_link(from, to); i >= 0) {
    links_[i].confidence = confidence;
    return i;
  }
  if (link_count_ == static_cast<int>(links_.size())) {
    *why = "link capacity (max_links) reached";
    return -1;
  }
  links_[link_count_] = Link{from, to, confidence, 0, 0};
  return link_count_++;
}

std::uint64_t WorldMap::state_hash() const {
  hal::Fnv1a h;
  for (int i = 0; i < room_count_; ++i) {
    h.add_bytes(rooms_[i].name.c_str(), rooms_[i].name.view().size());
    h.add(rooms_[i].grid.state_hash());
    h.add(static_cast<int>(rooms_[i].mapped));
  }
  for (int i = 0; i < place_count_; ++i) {
    const Place& p = places_[i];
    h.add_bytes(p.name.c_str(), p.name.view().size());
    h.add(p.room);
    h.add(p.pose_in_room.x);
    h.add(p.pose_in_room.y);
    h.add(p.pose_in_room.theta);
    h.add(p.grid.state_hash());
  }
  for (int i = 0; i < link_count_; ++i) {
    h.add(links_[i].from);
    h.add(links_[i].to);
    h.add(links_[i].confidence);
    h.add(links_[i].successes);
    h.add(links_[i].failures);
  }
  return h.value();
}

}  // namespace magellan::controller::core
