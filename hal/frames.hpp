// The messages between the robot (a HAL backend) and the controller: one SensorFrame in and
// one CommandFrame out per tick. Plain data, timestamp first, SI units (docs/architecture.md).
#pragma once

#include <array>
#include <cstdint>

namespace magellan::hal {

// Fixed capacities of the sensor suites the HAL carries: the Nomad 200's sonar and IR rings,
// and laser scans up to 361 rays -- a SICK LMS at 0.5 deg over 180 deg, as in the CARMEN logs
// recorded by real robots (hal/carmen); the Nomad's own laser uses 21.
inline constexpr int kSonarCount = 16;
inline constexpr int kIrCount = 16;
inline constexpr int kMaxLaserRays = 361;

struct SensorFrame {
  std::uint64_t timestamp_us = 0;  // robot clock at the time of the readings
  std::uint32_t sequence = 0;      // frame counter, increments by one per period

  // Sonar i points at turret angle + sonar_angle(i) (RobotConfig); a reading at the sonar's
  // max range means "no echo".
  std::array<float, kSonarCount> sonar_range_m{};
  std::uint16_t sonar_fresh = 0;  // bit i set when sonar i fired this period

  std::array<float, kIrCount> ir_range_m{};  // IR i shares sonar i's bearing
  std::uint16_t ir_fresh = 0;

  // Laser rangefinder: laser_count rays spread evenly over the configured arc, centred on the
  // turret heading laser_turret_rad (encoder frame) at which the scan was taken, turned by the
  // arc's configured centre bearing (LaserConfig::centre_rad).
  std::array<float, kMaxLaserRays> laser_range_m{};
  std::uint16_t laser_count = 0;  // 0 when no scan this period
  double laser_turret_rad = 0.0;

  // Encoders: position of the robot centre and the steering and turret angles, all in the
  // encoder (odometry) frame; angles in [0, 2 pi).
  double encoder_x_m = 0.0;
  double encoder_y_m = 0.0;
  double encoder_steering_rad = 0.0;
  double encoder_turret_rad = 0.0;

  std::uint32_t bumpers = 0;  // bit i set when bumper segment i is in contact
};

struct CommandFrame {
  std::uint64_t timestamp_us = 0;  // the sensor frame this command answers
  double translation_mps = 0.0;    // forward speed along the steering direction
  double steering_radps = 0.0;     // wheel steering rate (the base turns in place)
  double turret_radps = 0.0;       // turret rate relative to the ground

  // Encoder redefinition (the Nomad 200 "dp" and "da" calls): sets the encoders to these
  // values at the start of the next period. Continuous localization corrects through these.
  bool define_position = false;
  double define_x_m = 0.0;
  double define_y_m = 0.0;
  bool define_angle = false;
  double define_steering_rad = 0.0;
  double define_turret_rad = 0.0;
};

}  // namespace magellan::hal
