// DAMN-style arbitration (Rosenblatt's Distributed Architecture for Mobile Navigation, as the
// paper's reactive layer, 2.5): every active behaviour votes in [-1, 1] over the same
// candidates, the arbiter adds the votes with each behaviour's weight and takes the best
// candidate no behaviour vetoed (ties: the earlier candidate). Its speed then falls with the
// room the robot has: at most what stops it within the free path, scaled down as the gap to
// the nearest obstacle closes.
#pragma once

#include "controller/base/option_check.hpp"
#include "controller/navigation/avoid_obstacles.hpp"
#include "controller/navigation/drive_context.hpp"

namespace magellan::controller::navigation {

struct ArbiterOptions {
  // Weights: avoiding comes first, escaping overrides everything while it lasts, following
  // the link and keeping to a doorway's middle are on a par, caution near people tempers.
  double avoid_weight = 1.5;
  double move_weight = 1.0;
  double centering_weight = 1.0;
  double people_weight = 1.0;
  double escape_weight = 4.0;
  // Speed against clearance: full speed with slow_gap_m to the nearest obstacle, min_factor
  // of it at safety distance.
  double slow_gap_m = 0.6;
  double min_factor = 0.3;
};

void check(const ArbiterOptions& o, const base::OptionCheck& c);

struct BehaviourVotes {
  const Votes* votes = nullptr;  // null: the behaviour is silent this period
  double weight = 0.0;
};

struct Decision {
  int chosen = -1;               // candidate index (-1: everything vetoed: stand still)
  double score = 0.0;
  double translation_mps = 0.0;
  double steering_radps = 0.0;
};

class Arbiter {
 public:
  explicit Arbiter(const ArbiterOptions& options);
  Decision decide(const CandidateSet& cs, const BehaviourVotes* behaviours, int count, const Vetoes& vetoes,
                  const Clearances& cl, const AvoidObstacles& avoid) const;
  const ArbiterOptions& options() const { return opt_; }

 private:
  ArbiterOptions opt_;
};

}  // namespace magellan::controller::navigation
