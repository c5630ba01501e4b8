// The first check of every tick (docs/faults.md): whether the frame the backend handed over
// can be used at all, and which of its readings. A frame whose timestamp does not advance
// past the last one used, that lags the tick clock (the last frame used plus one period per
// tick since) by more than max_lag_s, or whose encoders are not finite is not used: the tick
// then only takes commands and holds its last velocities, down to zero once no frame has been
// used for more than stale_after_s (ArduPilot's 0.2 s: at 10 Hz two lost frames are ridden
// through, the third stops the robot). Readings that are not finite, negative, or
// beyond twice their sensor's max range are dropped from a frame that is used (a laser scan
// with such a ray is dropped whole), so they never reach odometry or a grid. Fixed size, no
// allocation; the tick clock is the only time it knows (the controller has no other).
#pragma once

#include <cstdint>

#include "controller/base/option_check.hpp"
#include "controller/core/messages.hpp"
#include "hal/frames.hpp"
#include "hal/robot_config.hpp"

namespace magellan::controller::core {

struct FrameGuardOptions {
  // No frame used for more than this and the velocities go to zero (ArduPilot's default
  // failsafe delay for lost sensor data).
  double stale_after_s = 0.2;
  // A frame older than the tick clock by more than this is late (one and a half periods at
  // 10 Hz: a frame of the previous period is fine, one of the period before that is not).
  double max_lag_s = 0.15;
  // A frame newer than the tick clock by more than this shows frames were lost (FramesMissed).
  double gap_after_s = 0.15;
  // Readings beyond this many times their sensor's max range are garbage (at and a little
  // beyond max range a reading means no return, as the HAL says).
  double range_limit_factor = 2.0;
};

// Limits of every field (base::OptionCheck).
void check(const FrameGuardOptions& o, const base::OptionCheck& c);

enum class FrameVerdict : std::uint8_t { kUse, kNotAdvancing, kLate, kNotFinite };

class FrameGuard {
 public:
  FrameGuard(const FrameGuardOptions& options, const hal::RobotConfig& robot);

  // Judges `in`; when it is used, `clean` is `in` without its bad readings (dropped() says
  // which). Counts the tick either way.
  FrameVerdict check(const hal::SensorFrame& in, hal::SensorFrame* clean);
  // Time since the last frame used, by the tick clock (0 in a tick whose frame is used).
  std::uint64_t age_us() const { return ticks_since_ * period_us_; }
  // More than stale_after_s since the last frame used.
  bool stale() const { return started_ && age_us() > stale_after_us_; }
  // What the last used frame lost (ReadingsDropped), and how far ahead of the tick clock it
  // was (0: on time).
  const ReadingsDropped& dropped() const { return dropped_; }
  bool any_dropped() const { return dropped_.sonar || dropped_.ir || dropped_.laser_scan; }
  std::uint64_t gap_us() const { return gap_us_; }
  std::uint64_t state_hash() const;

 private:
  bool bad(double range_m, double max_range_m) const;
  void drop_bad_readings(hal::SensorFrame* f);

  FrameGuardOptions options_;
  hal::RobotConfig robot_;
  std::uint64_t period_us_ = 0;
  std::uint64_t stale_after_us_ = 0;
  bool started_ = false;              // a frame has been used
  std::uint64_t last_us_ = 0;         // timestamp of the last frame used
  std::uint64_t ticks_since_ = 0;     // ticks since it
  ReadingsDropped dropped_;
  std::uint64_t gap_us_ = 0;
};

}  // namespace magellan::controller::core
