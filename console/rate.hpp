// How fast the simulated robot runs against the wall clock, and how many control periods a
// frame of the console runs at that rate. A frame never runs more than a bounded number of
// ticks, so the window keeps drawing whatever the robot is doing: sweeps and recognitions are
// jobs the controller spreads over many ticks anyway.
#pragma once

#include <optional>
#include <string_view>

namespace magellan::console {

enum class Rate {
  kPaused,    // no ticks, except one per step request
  kRealTime,  // one control period per period of wall time (1x)
  kTenTimes,  // ten periods per period of wall time (10x)
  kMax,       // as many as fit in the frame's tick budget
};

const char* to_string(Rate r);  // "paused", "1x", "10x", "max"
std::optional<Rate> rate_named(std::string_view name);

// Turns wall time into ticks for each frame.
class Pacer {
 public:
  // Periods of wall time a frame may catch up on at 1x and 10x: a slow frame (a window being
  // dragged, a stall) is not made up for later by a burst of ticks.
  static constexpr int kMaxCatchUpTicks = 30;
  // At max rate: ticks stop once they have taken this much of the frame (s), so that a frame
  // stays near 60 per second, and never more than this many ticks.
  static constexpr double kMaxRateBudget_s = 0.008;
  static constexpr int kMaxRateTicks = 4000;

  // Ticks the frame should run after elapsed_s of wall time at rate r, for a control period
  // of period_s. Fractions of a tick carry over to the next frame.
  int ticks_for(Rate r, double elapsed_s, double period_s);

 private:
  double debt_ = 0.0;  // ticks owed, fractional
};

}  // namespace magellan::console
