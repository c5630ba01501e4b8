#include "controller/map/world_map.hpp"

#include "hal/rng.hpp"
#include "hal/word_hash.hpp"

namespace magellan::controller::map {

const char* to_string(Refusal r) {
  switch (r) {
    case Refusal::kNone: return "accepted";
    case Refusal::kNameMissing: return "name missing";
    case Refusal::kNameTooLong: return "name too long";
    case Refusal::kNameTaken: return "a place of that name exists";
    case Refusal::kUnknownRoom: return "unknown room";
    case Refusal::kUnknownPlace: return "unknown place";
    case Refusal::kSameRoom: return "a room transform needs two different known rooms";
    case Refusal::kSamePlace: return "a link needs two different known places";
    case Refusal::kBadConfidence: return "link confidence must be in (0, 1]";
    case Refusal::kRoomCapacity: return "room capacity (max_rooms) reached";
    case Refusal::kPlaceCapacity: return "place capacity (max_places) reached";
    case Refusal::kLinkCapacity: return "link capacity (max_links) reached";
    case Refusal::kTransformCapacity: return "room transform capacity reached";
  }
  return "?";
}

namespace {
Refusal name_refusal(std::string_view name) {
  if (name.empty()) return Refusal::kNameMissing;
  if (!Name::fits(name)) return Refusal::kNameTooLong;
  return Refusal::kNone;
}
}  // namespace

WorldMap::WorldMap(const MapCapacity& c, const grid::EvidenceGridOptions& room_grid,
                   const grid::EvidenceGridOptions& g, int pooled_block)
    : capacity_(c) {
  rooms_.reserve(static_cast<std::size_t>(c.rooms));
  for (int i = 0; i < c.rooms; ++i) rooms_.push_back(Room{Name{}, grid::EvidenceGrid(room_grid), 0});
  places_.reserve(static_cast<std::size_t>(c.places));
  for (int i = 0; i < c.places; ++i)
    places_.push_back(Place{Name{}, RoomId{}, {}, grid::EvidenceGrid(g),
                            match::PooledGrid(match::PooledGridOptions{pooled_block}, g.width, g.height)});
  transforms_.resize(static_cast<std::size_t>(c.rooms * (c.rooms - 1) / 2 + 1));
  links_.resize(static_cast<std::size_t>(c.links));
}

RoomId WorldMap::find_room(std::string_view name) const {
  for (int i = 0; i < room_count_; ++i)
    if (rooms_[i].name == name) return RoomId(i);
  return RoomId{};
}

PlaceId WorldMap::find_place(std::string_view name) const {
  for (int i = 0; i < place_count_; ++i)
    if (places_[i].name == name) return PlaceId(i);
  return PlaceId{};
}

LinkId WorldMap::find_link(PlaceId from, PlaceId to) const {
  for (int i = 0; i < link_count_; ++i)
    if (links_[i].from == from && links_[i].to == to) return LinkId(i);
  return LinkId{};
}

RoomId WorldMap::add_room(std::string_view name, Refusal* why) {
  if ((*why = name_refusal(name)) != Refusal::kNone) return RoomId{};
  if (const RoomId i = find_room(name); i.valid()) return i;
  if (room_count_ == static_cast<int>(rooms_.size())) {
    *why = Refusal::kRoomCapacity;
    return RoomId{};
  }
  Room& r = rooms_[room_count_];
  r.name = Name(name);
  r.grid.clear();
  r.viewpoints = 0;
  r.mapped = false;
  return RoomId(room_count_++);
}

PlaceId WorldMap::add_place(std::string_view name, RoomId room, const hal::Pose2& pose, Refusal* why) {
  if ((*why = name_refusal(name)) != Refusal::kNone) return PlaceId{};
  if (find_place(name).valid()) *why = Refusal::kNameTaken;
  else if (!room.valid() || room.value >= room_count_) *why = Refusal::kUnknownRoom;
  else if (place_count_ == static_cast<int>(places_.size())) *why = Refusal::kPlaceCapacity;
  if (*why != Refusal::kNone) return PlaceId{};
  Place& p = places_[place_count_];
  p.name = Name(name);
  p.room = room;
  p.pose_in_room = pose;
  p.grid.clear();
  p.similar_count = 0;
  p.similarity_complete = false;
  return PlaceId(place_count_++);
}

bool WorldMap::set_room_transform(RoomId from, RoomId to, const hal::Pose2& from_to, Refusal* why) {
  *why = Refusal::kNone;
  if (!from.valid() || !to.valid() || from.value >= room_count_ || to.value >= room_count_) {
    *why = Refusal::kUnknownRoom;
    return false;
  }
  if (from == to) {
    *why = Refusal::kSameRoom;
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
    *why = Refusal::kTransformCapacity;
    return false;
  }
  transforms_[transform_count_++] = RoomTransform{from, to, from_to};
  return true;
}

std::optional<hal::Pose2> WorldMap::room_transform(RoomId a, RoomId b) const {
  for (int i = 0; i < transform_count_; ++i) {
    const RoomTransform& t = transforms_[i];
    if (t.from == a && t.to == b) return t.from_to;
    if (t.from == b && t.to == a) return t.from_to.inverse();
  }
  return std::nullopt;
}

std::optional<hal::Pose2> WorldMap::transform_between(RoomId a, RoomId b) const {
  if (!a.valid() || !b.valid() || a.value >= room_count_ || b.value >= room_count_) return std::nullopt;
  if (a == b) return hal::Pose2{};
  // Breadth first over the rooms (at most 64): to[r] maps a's frame into r's.
  constexpr int kMax = 64;
  std::array<hal::Pose2, kMax> to{};
  std::array<bool, kMax> seen{};
  std::array<int, kMax> queue{};
  int head = 0, tail = 0;
  queue[tail++] = a.value;
  seen[static_cast<std::size_t>(a.value)] = true;
  while (head < tail) {
    const int r = queue[head++];
    for (int i = 0; i < transform_count_; ++i) {
      const RoomTransform& t = transforms_[i];
      int next = -1;
      hal::Pose2 step;
      if (t.from.value == r) next = t.to.value, step = t.from_to;
      else if (t.to.value == r) next = t.from.value, step = t.from_to.inverse();
      if (next < 0 || seen[static_cast<std::size_t>(next)]) continue;
      seen[static_cast<std::size_t>(next)] = true;
      to[static_cast<std::size_t>(next)] = step * to[static_cast<std::size_t>(r)];
      if (next == b.value) return to[static_cast<std::size_t>(next)];
      queue[tail++] = next;
    }
  }
  return std::nullopt;
}

LinkId WorldMap::add_link(PlaceId from, PlaceId to, double confidence, Refusal* why) {
  *why = Refusal::kNone;
  if (!from.valid() || !to.valid() || from.value >= place_count_ || to.value >= place_count_)
    *why = Refusal::kUnknownPlace;
  else if (from == to)
    *why = Refusal::kSamePlace;
  else if (!(confidence > 0.0 && confidence <= 1.0))
    *why = Refusal::kBadConfidence;
  if (*why != Refusal::kNone) return LinkId{};
  if (const LinkId i = find_link(from, to); i.valid()) {
    links_[i.slot()].confidence = confidence;
    return i;
  }
  if (link_count_ == static_cast<int>(links_.size())) {
    *why = Refusal::kLinkCapacity;
    return LinkId{};
  }
  links_[link_count_] = Link{from, to, confidence, 0, 0};
  return LinkId(link_count_++);
}

void WorldMap::set_similarity(PlaceId place, const Similarity& s) {
  Place& p = places_[place.slot()];
  // Remove an older entry for the same place, then insert by score (ties: teaching order).
  int n = 0;
  for (int i = 0; i < p.similar_count; ++i)
    if (p.similar[i].other != s.other) p.similar[n++] = p.similar[i];
  p.similar_count = n;
  int at = 0;
  while (at < n && (p.similar[at].score > s.score ||
                    (p.similar[at].score == s.score && p.similar[at].other < s.other)))
    ++at;
  if (at >= kSimilarPlacesKept) return;
  if (p.similar_count < kSimilarPlacesKept) ++p.similar_count;
  for (int i = p.similar_count - 1; i > at; --i) p.similar[i] = p.similar[i - 1];
  p.similar[at] = s;
}

void WorldMap::forget_similarity(PlaceId other) {
  for (int k = 0; k < place_count_; ++k) {
    Place& p = places_[k];
    int n = 0;
    for (int i = 0; i < p.similar_count; ++i)
      if (p.similar[i].other != other) p.similar[n++] = p.similar[i];
    if (n != p.similar_count) p.similarity_complete = false;
    p.similar_count = n;
  }
}

void WorldMap::clear_similarity(PlaceId place) {
  places_[place.slot()].similar_count = 0;
  places_[place.slot()].similarity_complete = false;
}

std::uint64_t WorldMap::state_hash() const {
  hal::Fnv1a h;  // the names, byte by byte
  hal::WordHash w;  // everything else, a word a value (the hash runs every tick)
  for (int i = 0; i < room_count_; ++i) {
    h.add_bytes(rooms_[i].name.c_str(), rooms_[i].name.view().size());
    w.add(rooms_[i].grid.state_hash());
    w.add(rooms_[i].mapped);
    w.add(rooms_[i].viewpoints);
  }
  for (int i = 0; i < place_count_; ++i) {
    const Place& p = places_[i];
    h.add_bytes(p.name.c_str(), p.name.view().size());
    w.add(p.room.value);
    w.add(p.pose_in_room.x);
    w.add(p.pose_in_room.y);
    w.add(p.pose_in_room.theta);
    w.add(p.grid.state_hash());
    w.add(p.similar_count);
    w.add(p.similarity_complete);
    for (int k = 0; k < p.similar_count; ++k) {
      const Similarity& x = p.similar[k];
      w.add(x.other.value);
      w.add(x.score);
      w.add(x.self_score);
      w.add(x.known);
      w.add(x.transform.x);
      w.add(x.transform.y);
      w.add(x.transform.theta);
    }
  }
  for (int i = 0; i < transform_count_; ++i) {
    const RoomTransform& t = transforms_[i];
    w.add(t.from.value);
    w.add(t.to.value);
    w.add(t.from_to.x);
    w.add(t.from_to.y);
    w.add(t.from_to.theta);
  }
  for (int i = 0; i < link_count_; ++i) {
    w.add(links_[i].from.value);
    w.add(links_[i].to.value);
    w.add(links_[i].confidence);
    w.add(links_[i].successes);
    w.add(links_[i].failures);
  }
  h.add(w.value());
  return h.value();
}

}  // namespace magellan::controller::map
