// A small reactive driver that keeps a simulated robot moving without hitting things (often),
// for streams of driving in tests and the benchmark.
#pragma once

#include <algorithm>
#include <cmath>

#include "hal/frames.hpp"
#include "hal/geometry.hpp"
#include "hal/robot_config.hpp"

namespace magellan::hal::sim::test {

// Keeps the robot moving: forward when the way along the steering heading is clear, turning
// in place towards the clearer side when not, backing off after a bump; the turret sweeps.
class Wanderer {
 public:
  explicit Wanderer(const hal::RobotConfig& robot) : robot_(robot) {}

  hal::CommandFrame command(const hal::SensorFrame& f) {
    hal::CommandFrame c;
    c.timestamp_us = f.timestamp_us;
    c.turret_radps = 0.6;
    if (f.bumpers) backing_ = 8;
    if (backing_ > 0) {
      --backing_;
      c.translation_mps = -0.15;
      c.steering_radps = 0.8;
      return c;
    }
    // Clearance ahead and to each side, from sonar and IR, relative to the travel direction.
    double ahead = 1e9, left = 1e9, right = 1e9;
    const double rel_turret = f.encoder_turret_rad - f.encoder_steering_rad;
    for (int i = 0; i < robot_.sonar.count; ++i) {
      const double bearing = hal::wrap_angle(rel_turret + robot_.sonar_angle(i));
      double r = f.sonar_range_m[static_cast<std::size_t>(i)];
      if (f.ir_fresh & (1u << i)) r = std::min<double>(r, f.ir_range_m[static_cast<std::size_t>(i)] < robot_.ir.max_range_m ? f.ir_range_m[static_cast<std::size_t>(i)] : r);
      if (std::abs(bearing) < 0.6) ahead = std::min(ahead, r);
      else if (bearing > 0 && bearing < 1.8) left = std::min(left, r);
      else if (bearing < 0 && bearing > -1.8) right = std::min(right, r);
    }
    // Turn in place until the way is clear, keeping the side chosen when the turn began.
    if (ahead < (turn_ != 0 ? 1.3 : 0.9)) {
      if (turn_ == 0) turn_ = left > right ? 1 : -1;
      c.translation_mps = 0.0;
      c.steering_radps = 0.9 * turn_;
    } else {
      turn_ = 0;
      c.translation_mps = std::min(0.55, 0.25 * (ahead - 0.5));
      c.steering_radps = left < 0.7 ? -0.3 : (right < 0.7 ? 0.3 : 0.0);
    }
    return c;
  }

 private:
  hal::RobotConfig robot_;
  int backing_ = 0;
  int turn_ = 0;  // +1 turning left, -1 right, 0 driving
};

}  // namespace magellan::hal::sim::test
