// Move-to-place (paper 2.5): towards the next place's centre in the room frame, along the
// link's line (a carrot lookahead_m ahead on it), so a link through a doorway keeps to the
// line the operator taught. Arcs are voted by the progress they make towards the carrot;
// when it lies well to the side or behind, turning on the spot towards it is preferred.
#pragma once

#include "controller/base/option_check.hpp"
#include "controller/navigation/drive_context.hpp"

namespace magellan::controller::navigation {

struct MoveOptions {
  double lookahead_m = 0.7;      // carrot distance ahead on the link's line
  double probe_m = 0.5;          // path length over which a candidate's progress is judged
  double turn_on_spot_rad = 0.7; // carrot bearing beyond which the robot turns on the spot
  double near_goal_m = 0.6;      // within this, slower candidates are preferred
};

void check(const MoveOptions& o, const base::OptionCheck& c);

class MoveToPlace {
 public:
  explicit MoveToPlace(const MoveOptions& options);
  void vote(const DriveContext& ctx, const CandidateSet& cs, Votes* votes) const;
  // The carrot for a pose: the point lookahead_m ahead of its projection on the link.
  hal::Vec2 carrot(const DriveContext& ctx) const;

 private:
  MoveOptions opt_;
};

}  // namespace magellan::controller::navigation
