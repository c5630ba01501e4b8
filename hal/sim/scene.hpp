// What rays and the robot's body meet at one instant: the static segments (walls, furniture,
// closed doors) through the spatial index, and the people, few and moving, tested directly.
#pragma once

#include <cmath>
#include <span>

#include "hal/sim/person_walker.hpp"
#include "hal/sim/ray_index.hpp"

namespace magellan::hal::sim {

// a rotated by the rotation whose unit vector is r (complex multiplication): turns a
// sensor's fixed bearings by the turret heading without a sine or cosine per ray.
inline Vec2 rotate(Vec2 a, Vec2 r) { return {a.x * r.x - a.y * r.y, a.x * r.y + a.y * r.x}; }

// |v| by a plain square root (std::hypot, behind Vec2::norm, guards against overflow that
// cannot happen at room scale and costs several times more in the inner loops).
inline double length(Vec2 v) { return std::sqrt(hal::dot(v, v)); }

struct Scene {
  const RayIndex* index = nullptr;
  std::span<const PersonState> people;

  // Nearest hit along origin + t * dir (dir of unit length) for t in (min_t, max_t].
  bool cast(Vec2 origin, Vec2 dir, double max_t, hal::RayHit* hit, double min_t = 1e-9) const {
    bool found = false;
    double best = max_t;
    for (const PersonState& p : people) {
      if (auto h = hal::intersect_ray_circle(origin, dir, p.position, p.radius_m, best, min_t)) {
        best = h->distance;
        *hit = *h;
        found = true;
      }
    }
    // People first: a near person shortens the walk through the grid.
    if (index && index->cast(origin, dir, best, hit, min_t)) found = true;
    return found;
  }
};

}  // namespace magellan::hal::sim
