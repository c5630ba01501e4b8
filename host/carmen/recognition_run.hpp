// Place recognition on a CARMEN log (magellan carmen recognize). A laser fixed to the base sees
// a place over a stretch of its way, so places and trials are stretches (Stretch commands):
// places are taught along the first traversal -- a place every place_spacing_m of travel over
// new ground (host/carmen/track.hpp), its grid fused from the scans within window_m / 2 of
// travel either side -- and every later pass within trial_radius_m of a place, at whatever
// heading, is a trial: its recognition grid from the same window around the pass's scan
// nearest the place, recognized over 360 deg against every place. An answer is correct when it
// names the place and puts the robot within 6 in and 3 deg of the corrected pose.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "controller/recognition/recognizer.hpp"
#include "hal/carmen/carmen_log.hpp"
#include "hal/carmen/odometry_noise.hpp"
#include "host/carmen/track.hpp"

namespace magellan::host::carmen {

struct RecognitionRunOptions {
  // A place every this much travel over new ground: a pass then comes within half of it of
  // some place wherever it goes, and the places stay distinct beyond the recognizer's +-5 cell
  // window (0.6 m).
  double place_spacing_m = 3.0;
  // Place and recognition grids take the scans within half of this much travel either side of
  // their centre. A laser fixed to the base sees only what lies ahead of it, so a grid shows
  // the place's surroundings whichever way the robot passed only when its scans reach back
  // over the grid's extent: the default is the side of a place grid (128 cells of 4.69 in).
  double window_m = 15.24;
  double trial_radius_m = 0.5;  // a later pass this close to a place is a trial (the issue's)
  // At most this many scans either side of a centre (a robot standing still keeps scanning).
  int max_side_scans = 32;
  // Recognition from a stretch of travel slides along corridors: the recognizer's corridor
  // profile (RecognizerOptions::profile_cells) makes such answers ambiguous.
  bool corridor_profile = true;
  hal::carmen::OdometryNoise noise;  // odometry within the stretches
  std::uint64_t seed = 1;
  TrackOptions track;
};

// Limits of every field (controller/base/option_check.hpp).
void check(const RecognitionRunOptions& o, const controller::base::OptionCheck& c);

// A stretch of scans [first, last] centred on scan `scan`.
struct Window {
  int scan = 0, first = 0, last = 0;
};

struct CarmenTrial {
  int place = 0;                 // index of the place passed
  Window window;                 // the trial's stretch
  double offset_m = 0.0;         // from the place's centre
  double heading_change_deg = 0.0;  // pass heading minus the place's, wrapped
  controller::recognition::RecognitionStatus status = controller::recognition::RecognitionStatus::kNoPlaces;
  bool right_place = false;      // the answer names the place passed
  bool correct = false;          // ... recognized, within 6 in and 3 deg
  std::string answer;            // the place answered ("" for none)
  hal::Pose2 truth;              // the robot at the centre scan, room frame
  hal::Pose2 estimate;           // the answer, room frame
  double trans_err_m = 0.0, rot_err_deg = 0.0;  // of the answer (when one was named)
  double match_ms = 0.0;         // wall time of the ticks the recognition job ran in
  double evaluations = 0.0;
  int score = 0, margin = 0;
  double agreement = 0.0;  // of the recognition grid's known cells, the share the answer explains
  int deficit_x = -1, deficit_y = -1;  // the corridor profile (RecognizerOptions::profile_cells)
};

struct RecognitionRun {
  int scans = 0;
  std::vector<Window> places;
  std::vector<CarmenTrial> trials;
  bool timestamps = false;  // scans played at their logged times (else paced)
};

// The places and the trials of a track (what run_recognition teaches and tries).
std::vector<Window> plan_places(const Track& t, const RecognitionRunOptions& o);
std::vector<CarmenTrial> plan_trials(const Track& t, const std::vector<Window>& places,
                                     const RecognitionRunOptions& o);

RecognitionRun run_recognition(const hal::carmen::CarmenLog& log, const RecognitionRunOptions& options,
                               const std::function<void(int done, int total)>& progress);

}  // namespace magellan::host::carmen
