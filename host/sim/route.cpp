#include "host/sim/route.hpp"

#include "hal/sim/world_geometry.hpp"

namespace magellan::host::sim {

Route::Route(const hal::sim::World& w, const hal::sim::Layout* layout, std::uint64_t seed)
    : w_(w), solids_(hal::sim::solid_segments(w, hal::sim::arranged_furniture(w, layout))), rng_(seed) {}

bool Route::clear(hal::Vec2 a, hal::Vec2 b) const {
  return hal::sim::corridor_clearance(solids_, {a, b}) >= kLegHalfWidth_m;
}

int Route::nearest_place(hal::Vec2 p, const std::string& room) const {
  int best = -1;
  double best_d = 1e9;
  for (std::size_t i = 0; i < w_.places.size(); ++i) {
    const hal::sim::Place& pl = w_.places[i];
    if (pl.room != room) continue;
    const double d = (pl.pose.translation() - p).norm() + (clear(p, pl.pose.translation()) ? 0 : 100);
    if (d < best_d) best_d = d, best = static_cast<int>(i);
  }
  return best;
}

int Route::detour(const hal::sim::Place& p, std::vector<Leg>& legs) {
  const hal::Vec2 from = p.pose.translation();
  const hal::sim::Room* room = w_.find_room(p.room);
  for (int attempt = 0; attempt < 400; ++attempt) {
    const hal::Vec2 q{rng_.uniform(-7.0, 7.0), rng_.uniform(-7.0, 7.0)};
    const hal::Vec2 qw = room->frame.apply(q);
    if (!room->contains(qw) || hal::sim::clearance(solids_, qw) < 0.5 || (qw - from).norm() < 1.0 ||
        !clear(from, qw))
      continue;
    const int back = nearest_place(qw, p.room);
    if (!clear(qw, w_.places[static_cast<std::size_t>(back)].pose.translation())) continue;
    legs.push_back({qw, ""});
    legs.push_back({w_.places[static_cast<std::size_t>(back)].pose.translation(), ""});
    return back;
  }
  return -1;
}

int Route::plan(int at, std::vector<Leg>& legs) {
  const hal::sim::Place& p = w_.places[static_cast<std::size_t>(at)];
  const hal::Vec2 from = p.pose.translation();
  if (rng_.uniform() < 0.5) {  // a detour to a random clear point of the room
    if (const int back = detour(p, legs); back >= 0) return back;
  }
  std::vector<int> next;
  for (const hal::sim::Link& l : w_.links) {
    if (l.from == p.name) next.push_back(w_.place_index(l.to));
    if (l.bidirectional && l.to == p.name) next.push_back(w_.place_index(l.from));
  }
  if (next.empty()) return at;
  const int n = next[rng_.below(next.size())];
  const hal::sim::Place& q = w_.places[static_cast<std::size_t>(n)];
  if (q.room != p.room) {  // through the doorway: announce the room at its middle
    legs.push_back({(from + q.pose.translation()) * 0.5, q.room});
    legs.push_back({q.pose.translation(), ""});
  } else {
    legs.push_back({q.pose.translation(), ""});
  }
  return n;
}

}  // namespace magellan::host::sim
