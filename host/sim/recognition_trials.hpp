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
#include "host/failsafe_tally.hpp"
#include "host/run_loop.hpp"

namespace magellan::host::sim {

struct TrialOptions {
  int trials = 50;
  bool global = true;      // any heading, no prior (else the paper's +-5 deg, given as a prior)
  double offset_m = 0.5;   // largest distance of a trial pose from the place centre
  std::uint64_t seed = 1;  // of the trial poses
  // Context, as the robot has it after driving from its last place: before each trial it is
  // told a pose near the truth (the truth plus an odometry error of prior_error_m per axis and
  // prior_error_deg, normal, from the seed) and recognizes with that pose as a prior.
  bool pose_prior = false;
  double prior_error_m = 0.25;
  double prior_error_deg = 3.0;
  double prior_sigma_m = 0.5;  // the uncertainty the controller is told
  // Counts the controller's failsafe events when set (docs/faults.md).
  FailsafeTally* failsafes = nullptr;
};

// What a trial's answer was, judged against the truth; every trial has exactly one.
enum class Outcome : std::uint8_t {
  kCorrect,                // recognized, the right place, within 6 in and 3 deg
  kPoseOff,                // recognized, the right place, the pose farther off
  kWrongPlace,             // recognized, another place: the dangerous answer
  kAmbiguousWithTruth,     // ambiguous, the right place among the candidates
  kAmbiguousWithoutTruth,  // ambiguous, the right place not among them
  kUnknown,                // the best match explains too little
  kSweepFailed,            // the sweep did not complete (a stalled turret): no answer
  kNoPlaces,
};
const char* to_string(Outcome o);

struct Trial {
  Outcome outcome = Outcome::kNoPlaces;
  bool correct = false;      // outcome kCorrect
  bool right_place = false;  // the answered (best) place is the one the robot was put down at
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
  controller::recognition::RecognitionResult result;  // the recognizer's whole answer
  std::vector<std::string> candidates;                 // its candidates' place names, best first
  // How alike the best place and the runner-up are, as teaching measured it
  // (map::Similarity::distinctness both ways; 1 when not among each other's most alike).
  double distinct_best_runner = 1.0, distinct_runner_best = 1.0;
  int deficit_best_runner = -1;  // best's self score minus its score against the runner-up
  std::string closest;            // the place most alike to the best (teaching)
  int deficit_closest = -1;
  // The pose error along the answer's most uncertain axis (signed, m) and across it, and
  // whether the reported half-widths hold them.
  double err_along_m = 0.0, err_across_m = 0.0;
  bool uncertainty_covers = false;  // all three axes
  bool along_covered = false;       // the most uncertain axis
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
