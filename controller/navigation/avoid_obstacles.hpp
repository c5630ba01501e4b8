// Avoid-obstacles (paper 2.5): each candidate's path over a short horizon is checked against
// the obstacle memory. A path whose body comes within safety_m of a point before the robot
// could stop is vetoed; the others are voted by how far they run free and how much room they
// leave. Turning on the spot never moves the round body and is never vetoed.
#pragma once

#include "controller/base/option_check.hpp"
#include "controller/navigation/drive_context.hpp"

namespace magellan::controller::navigation {

struct AvoidOptions {
  double horizon_m = 1.5;        // path length checked per candidate
  double step_m = 0.1;           // between checked points along it
  double safety_m = 0.05;        // gap kept between the body and an obstacle point
  double comfort_m = 0.45;       // gap above which more room earns no more vote
  double decel_mps2 = 0.5;       // braking the stop distance assumes (under the base's limit)
  double reaction_s = 0.3;       // a period of latency and the acceleration ramp
};

void check(const AvoidOptions& o, const base::OptionCheck& c);

// Per candidate: how far its path runs before the body is within safety_m (horizon when
// clear) and the smallest gap along it.
struct Clearances {
  std::array<double, kMaxCandidates> free_m{};
  std::array<double, kMaxCandidates> gap_m{};
};

class AvoidObstacles {
 public:
  explicit AvoidObstacles(const AvoidOptions& options);
  void vote(const DriveContext& ctx, const CandidateSet& cs, Votes* votes, Vetoes* vetoes, Clearances* cl) const;
  // The distance needed to stop from speed v.
  double stop_distance(double v) const;
  const AvoidOptions& options() const { return opt_; }

 private:
  AvoidOptions opt_;
};

}  // namespace magellan::controller::navigation
