// A whole CARMEN log in memory (hal/carmen/log_reader.hpp reads it): its laser scans in order,
// the laser's geometry as the HAL carries it, and the robot it describes. The logs of the
// Radish data sets are a few megabytes at most; replaying one seeks back and forth in it.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "hal/carmen/log_reader.hpp"
#include "hal/robot_config.hpp"

namespace magellan::hal::carmen {

// How the log's scans reach the controller.
struct LaserGeometry {
  int beams = 0;              // per scan in the log
  double start_rad = 0.0;     // bearing of the first beam from the robot's heading
  double step_rad = 0.0;      // between beams
  // Every stride-th beam is carried: a scan of more than hal::kMaxLaserRays beams (a 0.25 deg
  // scanner) is thinned to fit; 1 for the logs of 180 to 361 beams.
  int stride = 1;
  int rays = 0;               // beams carried per scan
  double max_range_m = 0.0;   // a reading at or beyond this is no return
  double mount_offset_m = 0.0;  // laser ahead of the robot centre
};

struct CarmenLog {
  std::string source;                     // the file, for messages
  std::vector<LaserScan> scans;           // FLASER and ROBOTLASER1, in the log's order
  std::vector<OdometryRecord> odometry;   // ODOM lines (read and checked; scans carry poses)
  std::vector<Param> params;
  int lines = 0;                          // lines read
  bool truncated = false;                 // the log ended mid-line; that line was not read
  LaserGeometry laser;

  // The value of PARAM `name`, or nullptr.
  const std::string* param(std::string_view name) const;
};

// Reads a log. The robot pose of an FLASER scan is its logged (laser) pose moved back by
// PARAM robot_frontlaser_offset (0 when absent); a ROBOTLASER1 scan states both. The laser's
// max range (a reading at or beyond it is no return) is a ROBOTLASER1 line's, else PARAM
// robot_front_laser_max, else the largest reading of the log: the scanner's no-return value
// (50 m in ACES; MIT CSAIL's 81.91 m readings are beyond its PARAM's 50). Throws
// hal::io::ConfigError for a malformed line, a log without scans, or scans whose geometry
// differs from the first's (file:line).
CarmenLog read_log(const std::string& path);
// The same from records already parsed (tests); `source` names the log.
CarmenLog make_log(const std::string& source, std::vector<Record> records);

// The logged robot as the controller sees it: a laser fixed to the base (the turret never
// turns on its own), no sonar, no IR, limits from the log's PARAMs where it gives them.
RobotConfig robot_config(const CarmenLog& log, std::uint64_t period_us = 100000);

}  // namespace magellan::hal::carmen
