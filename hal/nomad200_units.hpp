// The Nomad 200's native units: distances in tenths of an inch, angles in tenths of a degree
// (0..3599), velocities per second in the same units. They exist only here: a backend speaks
// native units to the robot and SI to the controller through these conversions (docs/architecture.md).
#pragma once

#include <array>
#include <cstdint>

#include "hal/frames.hpp"

namespace magellan::hal::nomad200 {

inline constexpr double kMetresPerIn10 = 0.00254;           // 0.1 inch
inline constexpr double kRadPerDeg10 = 3.14159265358979323846 / 1800.0;  // 0.1 degree
inline constexpr std::int32_t kDeg10PerTurn = 3600;

std::int32_t metres_to_in10(double m);          // rounds to the nearest 0.1 in
double in10_to_metres(std::int32_t in10);
std::int32_t radians_to_deg10(double rad);      // rounds to the nearest 0.1 deg, no wrapping
double deg10_to_radians(std::int32_t deg10);
std::int32_t wrap_deg10(std::int32_t deg10);    // into [0, 3600)

// Readings as the robot reports them.
struct NativeReadings {
  std::uint64_t timestamp_us = 0;
  std::uint32_t sequence = 0;
  std::array<std::int32_t, kSonarCount> sonar_in10{};
  std::uint16_t sonar_fresh = 0;
  std::array<std::int32_t, kIrCount> ir_in10{};
  std::uint16_t ir_fresh = 0;
  std::array<std::int32_t, kMaxLaserRays> laser_in10{};
  std::uint16_t laser_count = 0;
  std::int32_t laser_turret_deg10 = 0;
  std::int32_t x_in10 = 0;
  std::int32_t y_in10 = 0;
  std::int32_t steering_deg10 = 0;  // [0, 3600)
  std::int32_t turret_deg10 = 0;    // [0, 3600)
  std::uint32_t bumpers = 0;
};

// Commands as the robot takes them (the "vm" velocity call and "dp"/"da" definitions).
struct NativeCommand {
  std::uint64_t timestamp_us = 0;
  std::int32_t translation_in10ps = 0;
  std::int32_t steering_deg10ps = 0;
  std::int32_t turret_deg10ps = 0;
  bool define_position = false;
  std::int32_t define_x_in10 = 0;
  std::int32_t define_y_in10 = 0;
  bool define_angle = false;
  std::int32_t define_steering_deg10 = 0;
  std::int32_t define_turret_deg10 = 0;
};

SensorFrame to_sensor_frame(const NativeReadings& r);
NativeReadings to_native(const SensorFrame& f);
NativeCommand to_native(const CommandFrame& c);
CommandFrame to_command_frame(const NativeCommand& n);

}  // namespace magellan::hal::nomad200
