// Simulated Polaroid sonar ring (docs/worlds.md; the specular reflection the paper's
// section 2.2.1 discusses). Each transducer's cone is sampled by a fan of rays; a ray that
// meets a surface at an incidence beyond the specular threshold reflects like a mirror and
// travels on, so a grazing wall reads long (the range of a reflected path is its total
// length) or gives no echo at all.
#pragma once

#include <vector>

#include "hal/rng.hpp"
#include "hal/robot_config.hpp"
#include "hal/sim/scene.hpp"
#include "hal/sim/sim_config.hpp"

namespace magellan::hal::sim {

// The noiseless return of one cone.
struct SonarEcho {
  bool echo = false;      // some ray came back within max range
  double range_m = 0.0;   // nearest return (path length) when echo
  // The chosen return came over a reflected path, or no ray echoed and every ray was lost
  // after reflecting (too long a path or too many bounces).
  bool specular = false;
};

struct SonarReading {
  double range_m = 0.0;   // what the transducer reports, in [min_range, max_range]
  bool specular = false;  // the geometry was specular and the reading not replaced by a fault
};

class SonarSim {
 public:
  SonarSim(const hal::SonarConfig& geometry, const SonarModel& model);

  // The echo of a cone whose transducer sits at origin looking along axis (unit vector).
  SonarEcho ping(const Scene& scene, Vec2 origin, Vec2 axis) const;

  // Reading of transducer i on a turret at centre facing turret_dir (unit vector, world
  // frame): the echo, then a dropout (reads max range), else a crosstalk echo (uniform between
  // min range and the true reading), else Gaussian noise of sigma_m + sigma_fraction * range,
  // clamped to [min_range, max_range].
  SonarReading read(const Scene& scene, Vec2 centre, Vec2 turret_dir, int i, hal::Rng& rng) const;

  int count() const { return geometry_.count; }

 private:
  struct Trace {
    bool echo = false;
    double range_m = 0.0;
    int bounces = 0;
  };
  Trace trace(const Scene& scene, Vec2 origin, Vec2 dir) const;

  hal::SonarConfig geometry_;
  SonarModel model_;
  double cos_specular_ = 0.0;
  std::vector<Vec2> bearings_;  // transducer bearings relative to the turret (unit vectors)
  std::vector<Vec2> fan_;       // ray directions relative to the cone axis (unit vectors)
};

}  // namespace magellan::hal::sim
