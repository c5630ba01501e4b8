// Simulated infrared proximity ring: a narrow beam sampled by a few rays, short range;
// anything beyond max range (or nothing) reads max range (docs/worlds.md).
#pragma once

#include <vector>

#include "hal/rng.hpp"
#include "hal/robot_config.hpp"
#include "hal/sim/scene.hpp"
#include "hal/sim/sim_config.hpp"

namespace magellan::hal::sim {

class IrSim {
 public:
  IrSim(const hal::IrConfig& geometry, const IrModel& model);

  // Noiseless range of sensor i (nearest hit over the beam's rays), max range when none.
  double true_range(const Scene& scene, Vec2 centre, Vec2 turret_dir, int i) const;
  // Reading of sensor i: dropout reads max range, otherwise the true range plus Gaussian
  // noise of sigma_m, clamped to [0, max_range]; no target stays at max range.
  double read(const Scene& scene, Vec2 centre, Vec2 turret_dir, int i, hal::Rng& rng) const;

  int count() const { return geometry_.count; }

 private:
  hal::IrConfig geometry_;
  IrModel model_;
  std::vector<Vec2> bearings_;
  std::vector<Vec2> fan_;
};

}  // namespace magellan::hal::sim
