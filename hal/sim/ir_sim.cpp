#include "hal/sim/ir_sim.hpp"

#include <algorithm>

namespace magellan::hal::sim {

IrSim::IrSim(const hal::IrConfig& geometry, const IrModel& model)
    : geometry_(geometry), model_(model) {
  for (int i = 0; i < geometry_.count; ++i)
    bearings_.push_back(hal::unit(geometry_.first_angle_rad + i * geometry_.spacing_rad));
  const int rays = std::max(1, model_.rays);
  for (int k = 0; k < rays; ++k) {
    const double a = rays == 1 ? 0.0 : -0.5 * geometry_.beam_rad + k * geometry_.beam_rad / (rays - 1);
    fan_.push_back(hal::unit(a));
  }
}

double IrSim::true_range(const Scene& scene, Vec2 centre, Vec2 turret_dir, int i) const {
  const Vec2 axis = rotate(bearings_[static_cast<std::size_t>(i)], turret_dir);
  const Vec2 origin = centre + axis * geometry_.mount_radius_m;
  double best = geometry_.max_range_m;
  hal::RayHit hit;
  for (const Vec2& f : fan_)
    if (scene.cast(origin, rotate(f, axis), best, &hit)) best = hit.distance;
  return best;
}

double IrSim::read(const Scene& scene, Vec2 centre, Vec2 turret_dir, int i, hal::Rng& rng) const {
  const double hi = geometry_.max_range_m;
  const double r = true_range(scene, centre, turret_dir, i);
  if (rng.chance(model_.dropout_probability) || r >= hi) return hi;
  return std::clamp(r + model_.sigma_m * rng.normal(), 0.0, hi);
}

}  // namespace magellan::hal::sim
