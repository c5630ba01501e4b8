#include "hal/sim/laser_sim.hpp"

#include <algorithm>
#include <cmath>

namespace magellan::hal::sim {

LaserSim::LaserSim(const hal::RobotConfig& robot, const LaserModel& model)
    : geometry_(robot.laser), model_(model), cos_max_incidence_(std::cos(model.max_incidence_rad)) {
  for (int k = 0; k < std::min(geometry_.rays, hal::kMaxLaserRays); ++k)
    fan_.push_back(hal::unit(robot.laser_angle(k)));
}

double LaserSim::read(const Scene& scene, Vec2 centre, Vec2 turret_dir, int k,
                      hal::Rng& rng) const {
  const double lo = geometry_.min_range_m, hi = geometry_.max_range_m;
  const Vec2 origin = centre + turret_dir * geometry_.mount_offset_m;
  const Vec2 dir = rotate(fan_[static_cast<std::size_t>(k)], turret_dir);
  hal::RayHit hit;
  if (!scene.cast(origin, dir, hi, &hit)) return hi;
  if (-hal::dot(dir, hit.normal) < cos_max_incidence_) return hi;  // too oblique: lost
  if (rng.chance(model_.dropout_probability)) return hi;
  return std::clamp(hit.distance + model_.sigma_m * rng.normal(), lo, hi);
}

}  // namespace magellan::hal::sim
