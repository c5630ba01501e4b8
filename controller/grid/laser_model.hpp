// Laser rangefinder model (paper 2.2.1; docs/recognition.md): one narrow ray per reading. Free
// evidence in every cell the ray crosses before the return, occupied evidence in the cell of
// the return; a ray with no return (max range) only clears, and only up to a limit (a dark or
// glancing surface may have swallowed the beam).
#pragma once

#include "controller/base/option_check.hpp"
#include "controller/grid/evidence_grid.hpp"
#include "hal/robot_config.hpp"

namespace magellan::controller::grid {

struct LaserModelOptions {
  // Log-odds added to the cell of the return (fixed-point units, 100/nat).
  int occupied_log_odds = 85;
  // Log-odds added to each cell the ray crosses before the return (negative: free).
  int free_log_odds = -40;
  // A ray without a return clears cells up to this range from the emitter.
  double no_return_free_range_m = 4.0;
};

// Limits of every field (base::OptionCheck).
void check(const LaserModelOptions& o, const base::OptionCheck& c);

class LaserModel {
 public:
  // Min and max range come from the robot's laser configuration. Throws std::invalid_argument
  // on invalid options.
  LaserModel(const LaserModelOptions& options, const hal::LaserConfig& laser);

  const LaserModelOptions& options() const { return options_; }
  const hal::LaserConfig& laser() const { return laser_; }

  // Fuses one ray from the emitter at `ray` (position and ray heading in the grid frame). A
  // range below the laser's min range is ignored; at or above its max range means no return.
  // Returns the number of cells changed.
  int fuse(EvidenceGrid& grid, const hal::Pose2& ray, double range_m) const;

 private:
  LaserModelOptions options_;
  hal::LaserConfig laser_;
};

}  // namespace magellan::controller::grid
