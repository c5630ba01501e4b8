#include "host/sim/free_space.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>

#include "hal/sim/world_geometry.hpp"

namespace magellan::host::sim {

FreeSpace::FreeSpace(const hal::sim::World& world, double radius_m, double margin_m, double cell_m)
    : cell_m_(cell_m) {
  const std::vector<hal::Segment> solids = hal::sim::solid_segments(world, world.furniture);
  double x0 = 1e9, y0 = 1e9, x1 = -1e9, y1 = -1e9;
  for (const hal::sim::Room& r : world.rooms)
    for (const hal::Vec2& p : r.outline) x0 = std::min(x0, p.x), y0 = std::min(y0, p.y), x1 = std::max(x1, p.x), y1 = std::max(y1, p.y);
  origin_ = {x0, y0};
  w_ = static_cast<int>(std::ceil((x1 - x0) / cell_m)) + 1;
  h_ = static_cast<int>(std::ceil((y1 - y0) / cell_m)) + 1;
  free_.assign(static_cast<std::size_t>(w_) * h_, false);
  for (int y = 0; y < h_; ++y)
    for (int x = 0; x < w_; ++x) {
      const hal::Vec2 c{x0 + (x + 0.5) * cell_m, y0 + (y + 0.5) * cell_m};
      free_[static_cast<std::size_t>(y) * w_ + x] = world.room_at(c) != nullptr && hal::sim::clearance(solids, c) >= radius_m + margin_m;
    }
}

int FreeSpace::cell(hal::Vec2 p) const {
  const int x = static_cast<int>((p.x - origin_.x) / cell_m_), y = static_cast<int>((p.y - origin_.y) / cell_m_);
  if (x < 0 || y < 0 || x >= w_ || y >= h_) return -1;
  return y * w_ + x;
}

double FreeSpace::shortest_m(hal::Vec2 from, hal::Vec2 to) const {
  const int s = cell(from), g = cell(to);
  if (s < 0 || g < 0) return -1.0;
  std::vector<double> dist(free_.size(), std::numeric_limits<double>::infinity());
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> q;
  dist[static_cast<std::size_t>(s)] = 0.0;
  q.push({0.0, s});
  constexpr int dx[] = {1, -1, 0, 0, 1, 1, -1, -1}, dy[] = {0, 0, 1, -1, 1, -1, 1, -1};
  while (!q.empty()) {
    const auto [d, c] = q.top();
    q.pop();
    if (d > dist[static_cast<std::size_t>(c)]) continue;
    if (c == g) break;
    const int cx = c % w_, cy = c / w_;
    for (int k = 0; k < 8; ++k) {
      const int nx = cx + dx[k], ny = cy + dy[k];
      if (nx < 0 || ny < 0 || nx >= w_ || ny >= h_) continue;
      const int n = ny * w_ + nx;
      if (!free_[static_cast<std::size_t>(n)] && n != g) continue;
      const double nd = d + cell_m_ * (k < 4 ? 1.0 : std::sqrt(2.0));
      if (nd < dist[static_cast<std::size_t>(n)]) dist[static_cast<std::size_t>(n)] = nd, q.push({nd, n});
    }
  }
  const double d = dist[static_cast<std::size_t>(g)];
  // The straight distance is a floor the cell route cannot beat.
  return std::isfinite(d) ? std::max(d, (to - from).norm()) : -1.0;
}

void ContactWatch::rebuild(const hal::sim::World& world) {
  solids_ = hal::sim::solid_segments(world, world.furniture);
}

bool ContactWatch::step(const hal::sim::Simulator& sim) {
  const hal::Vec2 p = sim.truth().pose.translation();
  constexpr double kTouch = 0.002;  // the bumpers' tolerance
  bool touching = hal::sim::clearance(solids_, p) < radius_m_ + kTouch;
  for (const hal::sim::PersonState& s : sim.people())
    if ((s.position - p).norm() < radius_m_ + s.radius_m + kTouch) touching = true;
  if (touching && !touching_) ++contacts_;
  touching_ = touching;
  return touching;
}

}  // namespace magellan::host::sim
