// What rays and the robot's body meet at one instant: the static segments (walls, furniture,
// closed doors) through the spatial index, and the people, few and moving, tested directly.
#pragma once

#include <span>

#include "hal/sim/person_walker.hpp"
#include "hal/sim/ray_index.hpp"

namespace magellan::sim {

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

}  // namespace magellan::sim
