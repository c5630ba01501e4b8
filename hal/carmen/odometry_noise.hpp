// The odometry error of a replayed log. A corrected log's poses are the truth; the encoders the
// controller reads count each period's true motion with this error, drawn from a seed, so that
// continuous localization has drift to correct. Per period, with the true motion ds ahead,
// dl sideways (both m) and dphi turned (rad), the encoders count
//   ds'   = ds (1 - translation_scale) + N(0, translation_sigma^2 |d|)
//   dl'   = dl + N(0, lateral_sigma^2 |d|)
//   dphi' = dphi (1 - rotation_scale) - rotation_drift d
//           + N(0, rotation_sigma_per_m^2 |d| + rotation_sigma_per_rad^2 |dphi|)
// where d = |(ds, dl)|: the simulator's law (hal/sim/sim_config.hpp) seen from the encoders'
// side. Variances add, so the law does not depend on the control period.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "hal/geometry.hpp"
#include "hal/rng.hpp"

namespace magellan::hal::carmen {

struct OdometryNoise {
  double translation_scale = 0.0;       // systematic: the wheels count this fraction short
  double translation_sigma = 0.0;       // m per sqrt(m): random slip along the way
  double lateral_sigma = 0.0;           // m per sqrt(m): sideways creep
  double rotation_drift = 0.0;          // rad per m: straight runs curve
  double rotation_scale = 0.0;          // systematic fraction of each turn missed
  double rotation_sigma_per_m = 0.0;    // rad per sqrt(m): heading random walk from driving
  double rotation_sigma_per_rad = 0.0;  // rad per sqrt(rad): heading noise from turning
};

// Limits of every field (each term >= 0, the scales below 0.5); throws std::invalid_argument
// naming the first field out of range. The backend checks its noise before it plays.
void check(const OdometryNoise& n);

// The built-in profiles:
//   none   the corrected motion exactly (teaching, maps)
//   nomad  the simulator's calibration of a Nomad 200 (assets/robot/nomad200.toml [sim.odometry]):
//          3 % scale, 2 cm/sqrt(m) slip, 0.0005 rad/m drift; a 100 m tour ends about 1 m and
//          3 deg off
//   rough  twice nomad's every term: a worn or slipping base
// nullopt for another name.
std::optional<OdometryNoise> odometry_noise_profile(std::string_view name);
std::vector<std::string> odometry_noise_profiles();

// The encoders' count of one period's true motion `truth` (robot frame: x ahead, y left,
// theta turned). Draws exactly three normals whatever the motion, so two replays from one
// seed see the same noise whatever they command.
Pose2 noisy_increment(const OdometryNoise& n, const Pose2& truth, Rng& rng);

}  // namespace magellan::hal::carmen
