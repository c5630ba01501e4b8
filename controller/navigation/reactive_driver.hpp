// The reactive layer that drives a link (paper 2.5): the obstacle memory, the behaviours
// (move-to-place, avoid-obstacles, doorway centring, caution near people, escape) and the
// arbiter, one decision per period. Replaces go-to-pose while navigating.
#pragma once

#include <cstdint>

#include "controller/base/option_check.hpp"
#include "controller/navigation/arbiter.hpp"
#include "controller/navigation/avoid_obstacles.hpp"
#include "controller/navigation/candidate_set.hpp"
#include "controller/navigation/doorway_centering.hpp"
#include "controller/navigation/escape.hpp"
#include "controller/navigation/move_to_place.hpp"
#include "controller/navigation/obstacle_memory.hpp"
#include "controller/navigation/people_caution.hpp"
#include "controller/navigation/place_network.hpp"

namespace magellan::controller::navigation {

struct NavigationOptions {
  NetworkOptions network;
  CandidateOptions candidates;
  ObstacleMemoryOptions obstacles;
  AvoidOptions avoid;
  MoveOptions move;
  CenteringOptions centering;
  PeopleOptions people;
  EscapeOptions escape;
  ArbiterOptions arbiter;
};

void check(const NavigationOptions& o, const base::OptionCheck& c);

// What the driver decided in a period, for reports and the console.
struct DriveReport {
  Decision decision;
  bool centering = false;
  bool people = false;
  bool escaping = false;
};

class ReactiveDriver {
 public:
  ReactiveDriver(const NavigationOptions& options, const hal::RobotConfig& robot);

  // Takes the frame's readings into the obstacle memory (every period, driving or not).
  void sense(const hal::SensorFrame& f, const hal::Pose2& pose, double turret_rad);
  // One decision on the link from -> goal.
  DriveReport drive(DriveContext ctx);
  // The encoders were redefined: pose' = t * pose.
  // Readings of sensors judged faulty stay out of the obstacle memory (see ObstacleMemory).
  void exclude(const grid::SensorMask* mask) { memory_.exclude(mask); }
  void moved_frame(const hal::Pose2& t) { memory_.transform(t); }
  void reset();  // a new link: progress watch and waits start again

  const ObstacleMemory& memory() const { return memory_; }
  const CandidateSet& candidates() const { return candidates_; }
  std::uint64_t state_hash() const;

 private:
  CandidateSet candidates_;
  ObstacleMemory memory_;
  AvoidObstacles avoid_;
  MoveToPlace move_;
  DoorwayCentering centering_;
  PeopleCaution people_;
  Escape escape_;
  Arbiter arbiter_;
  double last_speed_mps_ = 0.0;
  // Scratch, reserved as members.
  Votes avoid_votes_{}, move_votes_{}, centering_votes_{}, people_votes_{}, escape_votes_{};
  Vetoes vetoes_{};
  Clearances clearances_{};
};

}  // namespace magellan::controller::navigation
