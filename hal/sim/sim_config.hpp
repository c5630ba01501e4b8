// How the simulated robot departs from the ideal: odometry error, sensor noise, specular
// reflection. Loaded from the [sim] section of the robot file (assets/robot/nomad200.toml).
// A default-constructed SimConfig is the ideal robot: no slip, no noise, no faults, no
// specular reflection; tests start from it and switch on what they examine.
#pragma once

#include <string>
#include <string_view>

#include "hal/geometry.hpp"

namespace magellan::hal::sim {

// Odometry error (slip), applied to true motion while the encoders count the ideal motion.
// Per period with wheel travel ds (m) and commanded base rotation dphi (rad):
//   true ds   = ds * (1 + translation_scale) + N(0, translation_sigma^2 * |ds|)
//   true dphi = dphi * (1 + rotation_scale) + rotation_drift * ds
//               + N(0, rotation_sigma_per_m^2 * |ds| + rotation_sigma_per_rad^2 * |dphi|)
// plus lateral slip N(0, lateral_sigma^2 * |ds|) perpendicular to the travel direction.
// The simulator applies this per physics substep (variances add, so the per-period law is
// the same); the body rotation error (true dphi - dphi) turns both the steering and the
// turret headings, since the turret rides on the base.
struct OdometryError {
  double translation_scale = 0.0;       // systematic fraction (wheel diameter error)
  double translation_sigma = 0.0;       // m per sqrt(m)
  double lateral_sigma = 0.0;           // m per sqrt(m)
  double rotation_drift = 0.0;          // rad per m travelled (systematic heading drift)
  double rotation_scale = 0.0;          // systematic fraction of commanded rotation
  double rotation_sigma_per_m = 0.0;    // rad per sqrt(m)
  double rotation_sigma_per_rad = 0.0;  // rad per sqrt(rad)
};

struct SonarModel {
  int rays = 7;                          // rays sampling the cone
  double sigma_m = 0.0;                  // range noise, absolute
  double sigma_fraction = 0.0;           // range noise, fraction of range
  // Incidence (angle between the ray and the surface normal; 0 = head on) beyond which the
  // ray reflects on instead of echoing. pi/2: never.
  double specular_threshold_rad = hal::kPi / 2;
  int max_bounces = 0;                   // bounces followed before the ray is lost
  double dropout_probability = 0.0;      // a reading lost (reads max range)
  double crosstalk_probability = 0.0;    // a spurious short echo, uniform in range
};

struct IrModel {
  int rays = 3;                          // rays sampling the beam
  double sigma_m = 0.0;
  double dropout_probability = 0.0;
};

struct LaserModel {
  double sigma_m = 0.0;
  double dropout_probability = 0.0;
  double max_incidence_rad = hal::kPi / 2;  // beyond this the return is lost (reads max range)
};

struct SimConfig {
  OdometryError odometry;
  SonarModel sonar;
  IrModel ir;
  LaserModel laser;
  int physics_substeps = 4;              // integration steps per control period
  double index_cell_m = 0.5;             // bucket edge of the ray-casting grid
};

// Parses the [sim] table of a robot file; throws hal::io::ConfigError (file:line: key ...).
// Keys left out keep the ideal values above; unknown keys are errors.
SimConfig parse_sim_config(std::string_view toml_text, const std::string& source_name);
// The built-in configuration (the [sim] table of assets/robot/nomad200.toml).
SimConfig default_sim_config();

}  // namespace magellan::hal::sim
