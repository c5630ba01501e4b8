// Keep to a doorway's centre line: where obstacles close in on both sides ahead (a gap
// narrower than narrow_m, down to the 1 m doorways worlds may have), arcs are voted by how
// close they come to the arc that aims at the gap's middle. Silent elsewhere, and where the
// gap is narrower than the body: that is an obstacle ahead, not a doorway.
#pragma once

#include "controller/base/option_check.hpp"
#include "controller/navigation/drive_context.hpp"

namespace magellan::controller::navigation {

struct CenteringOptions {
  double narrow_m = 1.5;      // a gap narrower than this (both sides' points) is a doorway
  double ahead_m = 1.0;       // points this far ahead of the robot are considered
  double aim_m = 0.8;         // the middle is aimed at this far ahead
};

void check(const CenteringOptions& o, const base::OptionCheck& c);

class DoorwayCentering {
 public:
  explicit DoorwayCentering(const CenteringOptions& options);
  // False (and no votes) where there is no narrow gap ahead.
  bool vote(const DriveContext& ctx, const CandidateSet& cs, Votes* votes) const;

 private:
  CenteringOptions opt_;
};

}  // namespace magellan::controller::navigation
