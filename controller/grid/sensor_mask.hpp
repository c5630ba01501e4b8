// Which sensors' readings fusion leaves out: those the controller's sensor health judged
// faulty (controller/core/sensor_health.hpp). Plain fixed-size data; all clear: every reading
// is used.
#pragma once

#include <bitset>
#include <cstdint>

#include "hal/frames.hpp"

namespace magellan::controller::grid {

struct SensorMask {
  std::uint16_t sonar = 0;                 // bit i: sonar i left out
  std::uint16_t ir = 0;                    // bit i: IR i left out
  std::bitset<hal::kMaxLaserRays> laser;   // bit k: laser ray k left out

  bool sonar_out(int i) const { return (sonar >> i) & 1u; }
  bool ir_out(int i) const { return (ir >> i) & 1u; }
  bool any() const { return sonar != 0 || ir != 0 || laser.any(); }
};

}  // namespace magellan::controller::grid
