// Recognition trials in a simulated world (magellan recognize): per trial the robot is put
// down near a random place -- heading within +-5 deg of the place's (paper mode, given to the
// matcher as a prior) or anywhere (global mode) -- sweeps, recognizes, and the answer is
// scored against the simulated truth.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "controller/recognition/recognizer.hpp"
#include "hal/sim/simulator.hpp"
#include "host/run_loop.hpp"

namespace magellan::host::sim {

struct TrialOptions {
  int trials = 50;
  bool global = true;      // any heading, no prior (else the paper's +-5 deg, given as a prior)
  double offset_m = 0.5;   // largest distance of a trial pose from the place centre
  std::uint64_t seed = 1;  // of the trial poses
};

struct Trial {
  bool correct = false;      // right place, recognized, within 6 in and 3 deg
  bool right_place = false;  // the answered place is the one the robot was put down at
  double trans_err_m = 0.0;
  double rot_err_deg = 0.0;
  double match_ms = 0.0;     // wall time of the ticks the recognition job ran in
  double evaluations = 0.0;
  double sweep_s = 0.0;      // simulated
  controller::recognition::RecognitionStatus status = controller::recognition::RecognitionStatus::kNoPlaces;
  std::string place;         // where the robot was put down
  std::string answer;        // the place answered ("" for none)
  hal::Pose2 truth;          // in the place's room frame
  hal::Pose2 estimate;       // in the answered place's room frame
  int score = 0;
  int margin = 0;
};

// A random pose near a place that the robot fits at: within offset of the centre, clear of
// walls and furniture, inside the place's room.
hal::Pose2 trial_pose(const hal::sim::World& w, const hal::sim::Place& p, double offset, bool global,
                      hal::Rng& rng);

// Runs the trials on the controller `loop` drives (its map taught or loaded); progress(done)
// after each. Throws when a recognition does not finish.
std::vector<Trial> run_trials(hal::sim::Simulator& sim, RunLoop& loop, const TrialOptions& options,
                              const std::function<void(int done)>& progress);

}  // namespace magellan::host::sim
