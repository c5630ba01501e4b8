// Continuous localization on a CARMEN log (magellan carmen localize): the room grid is taught
// from the first traversal (every new-ground stretch, host/carmen/track.hpp, at the corrected
// poses), then the whole log is played from its first scan with noisy odometry
// (hal/carmen/odometry_noise.hpp), the operator giving only the first pose. The pose error
// against the corrected pose is sampled at every scan, in the room frame; with localize off
// the same noise gives dead reckoning.
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include "hal/carmen/carmen_log.hpp"
#include "hal/carmen/odometry_noise.hpp"
#include "host/carmen/track.hpp"

namespace magellan::host::carmen {

struct LocalizationRunOptions {
  hal::carmen::OdometryNoise noise;  // the encoders' error
  std::uint64_t seed = 1;            // of the noise
  bool localize = true;              // continuous localization (false: dead reckoning alone)
  bool learn_scale = true;           // learn the encoders' translation scale
  TrackOptions track;
};

// Limits of every field (controller/base/option_check.hpp).
void check(const LocalizationRunOptions& o, const controller::base::OptionCheck& c);

struct ScanSample {
  int scan = 0;
  double distance_m = 0.0;      // true path length at the scan
  double trans_err_m = 0.0;
  double heading_err_deg = 0.0; // estimate minus truth, signed
  bool revisit = false;         // over ground taught from other scans (not new ground)
  double scale = 1.0;           // the encoders' translation scale in use
};

struct CarmenLocalization {
  std::vector<ScanSample> samples;
  std::uint64_t accepted = 0, rejected = 0, recoveries = 0, recovered = 0, partial = 0;
  double translation_scale = 1.0;
  double correction_mean_m = 0.0;
  double distance_m = 0.0;
  int taught_scans = 0;          // scans fused into the room grid
  int room_width = 0, room_height = 0;
  bool timestamps = false;       // scans played at their logged times (else paced)
  double end_error_m() const { return samples.empty() ? 0.0 : samples.back().trans_err_m; }
};

CarmenLocalization run_localization(const hal::carmen::CarmenLog& log, const LocalizationRunOptions& options,
                                    const std::function<void(int done, int total)>& progress);

}  // namespace magellan::host::carmen
