// Simulated planar laser rangefinder: laser.rays rays over the arc centred on the turret
// heading, from an emitter mount_offset_m ahead of the robot centre (docs/worlds.md).
#pragma once

#include <vector>

#include "hal/rng.hpp"
#include "hal/robot_config.hpp"
#include "hal/sim/scene.hpp"
#include "hal/sim/sim_config.hpp"

namespace magellan::hal::sim {

class LaserSim {
 public:
  LaserSim(const hal::RobotConfig& robot, const LaserModel& model);

  // Ray k of a scan from a turret at centre facing turret_dir (unit vector): a return lost
  // beyond max_incidence_rad, by dropout or with nothing in range reads max range; otherwise
  // the range plus Gaussian noise of sigma_m, clamped to [min_range, max_range].
  double read(const Scene& scene, Vec2 centre, Vec2 turret_dir, int k, hal::Rng& rng) const;

  int rays() const { return static_cast<int>(fan_.size()); }

 private:
  hal::LaserConfig geometry_;
  LaserModel model_;
  double cos_max_incidence_ = 0.0;
  std::vector<Vec2> fan_;  // ray directions relative to the turret heading
};

}  // namespace magellan::hal::sim
