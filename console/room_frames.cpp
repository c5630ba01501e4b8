#include "console/room_frames.hpp"

#include <algorithm>
#include <deque>

namespace magellan::console {

namespace cm = controller::map;

RoomFrames::RoomFrames(const cm::WorldMap& map, const hal::sim::World* world) {
  const int n = map.room_count();
  frames_.assign(static_cast<std::size_t>(n), hal::Pose2{});
  std::vector<bool> placed(static_cast<std::size_t>(n), false);
  if (world) {
    from_world_ = true;
    for (const cm::RoomId r : cm::rooms(map))
      if (const hal::sim::Room* w = world->find_room(map.room(r).name.view())) {
        frames_[r.slot()] = w->frame;
        placed[r.slot()] = true;
      }
  }
  // The rest through the transforms: room b's frame is room a's composed with the inverse of
  // the map a -> b of coordinates.
  double next_x = 0.0;
  for (int root = 0; root < n; ++root) {
    if (placed[static_cast<std::size_t>(root)]) continue;
    frames_[static_cast<std::size_t>(root)] = {next_x, 0.0, 0.0};
    placed[static_cast<std::size_t>(root)] = true;
    std::deque<int> todo{root};
    while (!todo.empty()) {
      const cm::RoomId a(todo.front());
      todo.pop_front();
      for (const cm::RoomId b : cm::rooms(map)) {
        if (placed[b.slot()]) continue;
        if (const auto t = map.room_transform(a, b)) {
          frames_[b.slot()] = frames_[a.slot()] * t->inverse();
          placed[b.slot()] = true;
          todo.push_back(b.value);
        }
      }
    }
    for (const hal::Pose2& f : frames_) next_x = std::max(next_x, f.x + 16.0);
  }
}

}  // namespace magellan::console
