#include "hal/sim/world_geometry.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace magellan::hal::sim {

std::vector<Furniture> arranged_furniture(const World& world, const Layout* layout) {
  std::vector<Furniture> out = world.furniture;
  if (!layout) return out;
  for (const FurnitureMove& m : layout->moves) {
    auto it = std::find_if(out.begin(), out.end(),
                           [&](const Furniture& f) { return f.name == m.furniture; });
    if (it == out.end()) continue;
    if (m.removed) {
      out.erase(it);
    } else if (m.pose) {
      it->pose = *m.pose;
    }
  }
  out.insert(out.end(), layout->added.begin(), layout->added.end());
  return out;
}

std::vector<Segment> solid_segments(const World& world, const std::vector<Furniture>& furniture) {
  std::vector<Segment> out = world.walls;
  for (const Furniture& f : furniture)
    for (const Segment& s : f.segments()) out.push_back(s);
  for (const Door& d : world.doors)
    if (d.closed) out.push_back(d.span);
  return out;
}

double clearance(const std::vector<Segment>& solids, Vec2 p) {
  double best = std::numeric_limits<double>::infinity();
  for (const Segment& s : solids) best = std::min(best, hal::distance_point_segment(p, s));
  return best;
}

double corridor_clearance(const std::vector<Segment>& solids, const Segment& leg) {
  double best = std::numeric_limits<double>::infinity();
  for (const Segment& s : solids) best = std::min(best, segment_distance(leg, s));
  return best;
}

bool segments_intersect(const Segment& a, const Segment& b) {
  const Vec2 r = a.b - a.a, s = b.b - b.a, w = b.a - a.a;
  const double denom = hal::cross(r, s);
  if (std::abs(denom) < 1e-15) {
    // Parallel: they meet only when collinear and overlapping.
    if (std::abs(hal::cross(w, r)) > 1e-12) return false;
    const double rr = hal::dot(r, r);
    if (rr == 0.0) return hal::distance_point_segment(a.a, b) < 1e-12;
    const double t0 = hal::dot(w, r) / rr, t1 = hal::dot(b.b - a.a, r) / rr;
    return std::max(t0, t1) >= 0.0 && std::min(t0, t1) <= 1.0;
  }
  const double t = hal::cross(w, s) / denom, u = hal::cross(w, r) / denom;
  return t >= 0.0 && t <= 1.0 && u >= 0.0 && u <= 1.0;
}

double segment_distance(const Segment& a, const Segment& b) {
  if (segments_intersect(a, b)) return 0.0;
  return std::min({hal::distance_point_segment(a.a, b), hal::distance_point_segment(a.b, b),
                   hal::distance_point_segment(b.a, a), hal::distance_point_segment(b.b, a)});
}

bool inside_furniture(const Furniture& f, Vec2 p) {
  const Vec2 q = f.pose.inverse().apply(p);
  return std::abs(q.x) < 0.5 * f.length_m && std::abs(q.y) < 0.5 * f.width_m;
}

const Furniture* furniture_at(const std::vector<Furniture>& furniture, Vec2 p) {
  for (const Furniture& f : furniture)
    if (inside_furniture(f, p)) return &f;
  return nullptr;
}

double room_extent_in_frame(const Room& room) {
  const Pose2 inv = room.frame.inverse();
  double extent = 0.0;
  for (const Vec2& v : room.outline) {
    const Vec2 q = inv.apply(v);
    extent = std::max({extent, std::abs(q.x), std::abs(q.y)});
  }
  return extent;
}

double polygon_area(const std::vector<Vec2>& polygon) {
  double twice = 0.0;
  for (std::size_t i = 0, j = polygon.size() - 1; i < polygon.size(); j = i++)
    twice += hal::cross(polygon[j], polygon[i]);
  return 0.5 * twice;
}

}  // namespace magellan::hal::sim
