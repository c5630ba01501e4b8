// What the robot is: the Nomad 200's geometry, limits and sensor layout. Values come from
// assets/robot/nomad200.toml (spec-sheet defaults, read by hal/io/robot_config_file.hpp);
// code holds no robot constants.
#pragma once

#include <cstdint>
#include <string>

#include "hal/frames.hpp"

namespace magellan::hal {

struct BaseConfig {
  double radius_m = 0.0;                 // body radius, for collisions and clearance
  double max_translation_mps = 0.0;      // |translation velocity| limit
  double max_translation_accel = 0.0;    // m/s^2
  double max_steering_radps = 0.0;       // |steering rate| limit
  double max_steering_accel = 0.0;       // rad/s^2
  double max_turret_radps = 0.0;         // |turret rate| limit
  double max_turret_accel = 0.0;         // rad/s^2
  int bumper_segments = 0;               // bumper ring split into this many equal arcs
  // Resolution of the steering and turret encoders and of the angles they can be defined to
  // (0.1 deg on the Nomad 200); 0: continuous.
  double angle_resolution_rad = 0.0;
};

struct SonarConfig {
  int count = kSonarCount;        // transducers on the turret ring
  double first_angle_rad = 0.0;   // bearing of sonar 0 relative to the turret heading
  double spacing_rad = 0.0;       // bearing step between neighbours (CCW)
  double mount_radius_m = 0.0;    // distance of the transducers from the robot centre
  double min_range_m = 0.0;       // shorter echoes read as this
  double max_range_m = 0.0;       // no echo reads as this
  double cone_rad = 0.0;          // full width of the beam
};

struct IrConfig {
  int count = kIrCount;
  double first_angle_rad = 0.0;
  double spacing_rad = 0.0;
  double mount_radius_m = 0.0;
  double max_range_m = 0.0;  // nothing nearer reads as this
  double beam_rad = 0.0;     // full width of the (narrow) beam
};

struct LaserConfig {
  int rays = 0;                // rays per scan, <= kMaxLaserRays
  double arc_rad = 0.0;        // full arc covered by the rays, centred on the turret heading
  // Bearing of the arc's centre from the turret heading: 0 on the Nomad; a logged scan of 180
  // rays at 1 deg from -90 deg is centred half a degree right of ahead.
  double centre_rad = 0.0;
  double mount_offset_m = 0.0; // forward offset of the emitter from the robot centre
  double min_range_m = 0.0;
  double max_range_m = 0.0;    // no return reads as this
};

struct RobotConfig {
  std::string name;
  std::uint64_t period_us = 100000;  // control period (10 Hz)
  BaseConfig base;
  SonarConfig sonar;
  IrConfig ir;
  LaserConfig laser;

  double period_s() const { return static_cast<double>(period_us) * 1e-6; }
  double sonar_angle(int i) const { return sonar.first_angle_rad + i * sonar.spacing_rad; }
  double ir_angle(int i) const { return ir.first_angle_rad + i * ir.spacing_rad; }
  // Bearing of laser ray k relative to the turret heading.
  double laser_angle(int k) const {
    return laser.centre_rad +
           (laser.rays <= 1 ? 0.0 : -0.5 * laser.arc_rad + k * laser.arc_rad / (laser.rays - 1));
  }
};

}  // namespace magellan::hal
