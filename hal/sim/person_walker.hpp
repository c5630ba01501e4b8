// People walking their paths in a simulated world (docs/worlds.md): along a polyline at
// a constant speed, pausing at each vertex, round a closed loop or to the end and back; one
// kept waiting by the robot for longer than their patience turns round.
#pragma once

#include <vector>

#include "hal/sim/world.hpp"

namespace magellan::hal::sim {

// Where a person is, for sensors, collisions and reports.
struct PersonState {
  Vec2 position;
  double radius_m = 0.0;
};

class PersonWalker {
 public:
  // Progress along the path; a value type so a step can be proposed and then taken or not.
  struct Progress {
    int at = 0;               // vertex walked from
    int next = 0;             // vertex walked to
    int direction = 1;        // +1 forward, -1 back (paths that are not loops)
    double along_m = 0.0;     // distance walked from vertex `at`
    double pause_left_s = 0.0;
  };

  explicit PersonWalker(const Person& person);

  // The progress after walking dt seconds from the current one (nothing changes).
  Progress propose(double dt) const;
  void commit(const Progress& p) {
    progress_ = p;
    waited_s_ = 0.0;
  }
  // The person could not take the proposed step (the robot is in the way) for dt seconds;
  // once that has lasted the person's patience, they turn round and walk the path back (and
  // true is returned).
  bool wait(double dt);
  Vec2 position() const { return position_of(progress_); }
  Vec2 position_of(const Progress& p) const;
  double radius_m() const { return radius_; }
  PersonState state() const { return {position(), radius_}; }

 private:
  int successor(int vertex, int& direction) const;

  std::vector<Vec2> path_;
  double speed_ = 0.0;
  double radius_ = 0.0;
  double pause_ = 0.0;
  double patience_ = 0.0;
  double waited_s_ = 0.0;
  bool loop_ = false;
  Progress progress_;
};

}  // namespace magellan::hal::sim
