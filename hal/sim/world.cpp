#include "hal/sim/world.hpp"

namespace magellan::hal::sim {

std::array<Vec2, 4> Furniture::corners() const {
  const double hl = 0.5 * length_m, hw = 0.5 * width_m;
  return {pose.apply({hl, hw}), pose.apply({-hl, hw}), pose.apply({-hl, -hw}),
          pose.apply({hl, -hw})};
}

std::array<Segment, 4> Furniture::segments() const {
  const auto c = corners();
  return {Segment{c[0], c[1]}, Segment{c[1], c[2]}, Segment{c[2], c[3]}, Segment{c[3], c[0]}};
}

bool Room::contains(Vec2 p) const {
  bool inside = false;
  const std::size_t n = outline.size();
  for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
    const Vec2 a = outline[i], b = outline[j];
    if ((a.y > p.y) != (b.y > p.y) && p.x < (b.x - a.x) * (p.y - a.y) / (b.y - a.y) + a.x)
      inside = !inside;
  }
  return inside;
}

const Room* World::find_room(std::string_view n) const {
  for (const auto& r : rooms)
    if (r.name == n) return &r;
  return nullptr;
}
const Place* World::find_place(std::string_view n) const {
  for (const auto& p : places)
    if (p.name == n) return &p;
  return nullptr;
}
const Layout* World::find_layout(std::string_view n) const {
  for (const auto& l : layouts)
    if (l.name == n) return &l;
  return nullptr;
}
int World::room_index(std::string_view n) const {
  for (std::size_t i = 0; i < rooms.size(); ++i)
    if (rooms[i].name == n) return static_cast<int>(i);
  return -1;
}
int World::place_index(std::string_view n) const {
  for (std::size_t i = 0; i < places.size(); ++i)
    if (places[i].name == n) return static_cast<int>(i);
  return -1;
}
const Room* World::room_at(Vec2 p) const {
  for (const auto& r : rooms)
    if (r.contains(p)) return &r;
  return nullptr;
}
Pose2 World::place_in_room_frame(const Place& p) const {
  const Room* r = find_room(p.room);
  return r ? r->frame.inverse() * p.pose : p.pose;
}

}  // namespace magellan::hal::sim
