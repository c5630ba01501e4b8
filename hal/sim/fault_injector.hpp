// Applies the faults of docs/faults.md to the simulated robot: to its physics (turret stall,
// wheel slip), to the readings it takes (in the robot's native units, so a stuck range is
// quantised as a real one), and to the frames it delivers (late, repeated, missing, garbled).
// Its random draws come from a stream of its own, taken only while a fault is active, so a
// run without faults is the same as before faults existed.
#pragma once

#include <cstdint>
#include <deque>
#include <vector>

#include "hal/frames.hpp"
#include "hal/nomad200_units.hpp"
#include "hal/rng.hpp"
#include "hal/robot_config.hpp"
#include "hal/sim/fault.hpp"

namespace magellan::hal::sim {

class FaultInjector {
 public:
  // Throws std::invalid_argument when a fault names a sensor or segment the robot lacks.
  FaultInjector(std::vector<Fault> faults, const hal::RobotConfig& robot, std::uint64_t seed,
                std::uint64_t armed_us);

  bool turret_stalled(std::uint64_t now_us) const;
  // True travel over counted travel this period (1 outside slip bursts).
  double travel_factor(std::uint64_t now_us) const;
  // Sensor faults on the readings just taken (native units).
  void readings(hal::nomad200::NativeReadings& r, std::uint64_t now_us);
  // A garbled field in the frame (SI), when a frame-garbage fault draws one.
  void garble(hal::SensorFrame& f, std::uint64_t now_us);
  // Periods to run without a frame after this one (frame-missing), 0 mostly.
  int frames_lost(std::uint64_t now_us);
  // The frame to deliver this period given the one just taken and the one delivered last.
  const hal::SensorFrame& deliver(const hal::SensorFrame& taken, const hal::SensorFrame& last,
                                  std::uint64_t now_us);
  const std::vector<Fault>& faults() const { return faults_; }

 private:
  bool active(const Fault& f, std::uint64_t now_us) const;
  bool any(FaultKind k, std::uint64_t now_us, const Fault** which = nullptr) const;
  void laser_sector(const Fault& f, hal::nomad200::NativeReadings& r) const;

  std::vector<Fault> faults_;
  hal::RobotConfig robot_;
  hal::Rng rng_;
  std::uint64_t armed_us_ = 0;
  std::deque<hal::SensorFrame> late_;  // frames taken, waiting for their delay
};

}  // namespace magellan::hal::sim
