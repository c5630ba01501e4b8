// Escape when stuck: a bumper pressed ahead, or no progress while driving for stuck_s (the
// wheels stall against something the sensors missed, or the robot dithers in a corner).
// For escape_s the behaviour then votes for backing away and turning on the spot.
#pragma once

#include <cstdint>

#include "controller/base/option_check.hpp"
#include "controller/navigation/drive_context.hpp"

namespace magellan::controller::navigation {

struct EscapeOptions {
  double stuck_s = 6.0;         // driving this long without moving min_progress_m is stuck
  double min_progress_m = 0.1;
  double escape_s = 2.5;        // how long an escape lasts
};

void check(const EscapeOptions& o, const base::OptionCheck& c);

class Escape {
 public:
  explicit Escape(const EscapeOptions& options);
  // Watches progress; true (and votes) while escaping.
  bool vote(const DriveContext& ctx, const CandidateSet& cs, Votes* votes);
  void reset();
  // Waiting for someone ahead is not being stuck: the no-progress clock starts again.
  void hold(std::uint64_t now_us) { if (now_us >= until_us_) anchor_us_ = 0; }
  int escapes() const { return escapes_; }
  std::uint64_t state_hash() const;

 private:
  EscapeOptions opt_;
  hal::Vec2 anchor_;            // where the robot was when progress was last made
  std::uint64_t anchor_us_ = 0;
  std::uint64_t until_us_ = 0;  // escaping until then
  int escapes_ = 0;
};

}  // namespace magellan::controller::navigation
