// Slow near people, and wait for them: an obstacle point ahead where the room grid has free
// floor is something that was not there when the room was mapped -- most often a person. The
// behaviour then prefers the slowest arcs, and standing still when it is close; after
// wait_s it falls silent, so avoid-obstacles takes the robot round someone who stays (or
// walks the corridor's centre line towards it). Needs a room grid; silent without one.
#pragma once

#include <cstdint>

#include "controller/base/option_check.hpp"
#include "controller/navigation/drive_context.hpp"

namespace magellan::controller::navigation {

struct PeopleOptions {
  double ahead_m = 1.4;        // how far ahead someone slows the robot
  double half_angle_rad = 0.8; // either side of the heading
  double stop_m = 0.7;         // nearer than this, standing still is preferred
  double wait_s = 6.0;         // waiting this long, the robot goes round instead
  int min_points = 2;          // unmapped points needed (one could be a sonar artefact)
};

void check(const PeopleOptions& o, const base::OptionCheck& c);

class PeopleCaution {
 public:
  explicit PeopleCaution(const PeopleOptions& options);
  // False (no votes) when nobody is ahead or the wait is over.
  bool vote(const DriveContext& ctx, const CandidateSet& cs, Votes* votes);
  void reset() { since_us_ = 0; }
  std::uint64_t state_hash() const { return since_us_; }

 private:
  // Distance to the nearest unmapped point ahead (a large value when fewer than min_points).
  double nearest_unmapped(const DriveContext& ctx) const;

  PeopleOptions opt_;
  std::uint64_t since_us_ = 0;  // when someone was first seen ahead (0: nobody)
};

}  // namespace magellan::controller::navigation
