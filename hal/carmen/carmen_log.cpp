// Loading a CARMEN log and describing the robot that recorded it.
#include "hal/carmen/carmen_log.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>

#include "hal/frames.hpp"
#include "hal/io/config_error.hpp"

namespace magellan::hal::carmen {

using hal::io::ConfigError;

const std::string* CarmenLog::param(std::string_view name) const {
  for (const Param& p : params)
    if (p.name == name) return &p.value;
  return nullptr;
}

namespace {

// A PARAM as a number, or `fallback` when absent or not a number.
double param_number(const CarmenLog& log, std::string_view name, double fallback) {
  const std::string* v = log.param(name);
  if (!v) return fallback;
  double x = 0.0;
  const auto [end, ec] = std::from_chars(v->data(), v->data() + v->size(), x);
  return ec == std::errc() && end == v->data() + v->size() && std::isfinite(x) ? x : fallback;
}

// The geometry of the first scan; every later one must match it.
void set_geometry(CarmenLog& log) {
  const LaserScan& first = log.scans.front();
  LaserGeometry& g = log.laser;
  g.beams = static_cast<int>(first.ranges.size());
  g.start_rad = first.start_rad;
  g.step_rad = first.step_rad;
  g.stride = g.beams <= kMaxLaserRays ? 1 : (g.beams - 1 + kMaxLaserRays - 2) / (kMaxLaserRays - 1);
  g.rays = (g.beams - 1) / g.stride + 1;
  // The laser's offset on the robot (ROBOTLASER1 states both poses): forward and turned.
  const Pose2 mount = first.robot.inverse() * first.laser;
  g.mount_offset_m = mount.x;
  g.start_rad += mount.theta;
  float largest = 0.0f;
  for (const LaserScan& s : log.scans) {
    if (static_cast<int>(s.ranges.size()) != g.beams || std::abs(s.step_rad - first.step_rad) > 1e-9 ||
        std::abs(s.start_rad - first.start_rad) > 1e-9)
      throw ConfigError(log.source, s.line,
                        "the scan's geometry (" + std::to_string(s.ranges.size()) +
                            " beams) differs from the first scan's (line " + std::to_string(first.line) +
                            ", " + std::to_string(g.beams) + " beams)");
    for (const float r : s.ranges) largest = std::max(largest, r);
  }
  // ROBOTLASER1 states its max range; an FLASER log may say it in a PARAM, else its largest
  // reading is the scanner's no-return value.
  const double param_max = param_number(log, "robot_front_laser_max", 0.0);
  g.max_range_m = first.robot_laser ? first.max_range_m : param_max > 0.0 ? param_max : static_cast<double>(largest);
  if (!(g.max_range_m > 0.0)) throw ConfigError(log.source, first.line, "every reading of the log is 0");
}

}  // namespace

CarmenLog make_log(const std::string& source, std::vector<Record> records) {
  CarmenLog log;
  log.source = source;
  for (Record& r : records) {
    if (auto* s = std::get_if<LaserScan>(&r)) log.scans.push_back(std::move(*s));
    else if (auto* o = std::get_if<OdometryRecord>(&r)) log.odometry.push_back(*o);
    else log.params.push_back(std::move(std::get<Param>(r)));
  }
  if (log.scans.empty()) throw ConfigError(source, 0, "the log has no FLASER or ROBOTLASER1 scans");
  // FLASER logs the laser's pose; the robot centre is behind it by the front laser offset.
  const double offset = param_number(log, "robot_frontlaser_offset", 0.0);
  for (LaserScan& s : log.scans)
    if (!s.robot_laser) s.robot = s.laser * Pose2{-offset, 0.0, 0.0};
  set_geometry(log);
  return log;
}

CarmenLog read_log(const std::string& path) {
  LogReader reader(path);
  std::vector<Record> records;
  Record r;
  while (reader.next(&r)) records.push_back(std::move(r));
  CarmenLog log = make_log(path, std::move(records));
  log.lines = reader.line();
  log.truncated = reader.truncated();
  return log;
}

RobotConfig robot_config(const CarmenLog& log, std::uint64_t period_us) {
  RobotConfig c;
  c.name = "CARMEN log " + std::filesystem::path(log.source).filename().string();
  c.period_us = period_us;
  // The backend plays the log whatever is commanded; the limits describe the robot for the
  // controller's motion code, from the log where it says.
  BaseConfig& b = c.base;
  b.radius_m = 0.5 * param_number(log, "robot_width", 0.5);
  b.max_translation_mps = param_number(log, "robot_max_t_vel", 1.0);
  b.max_translation_accel = param_number(log, "robot_acceleration", 0.5);
  b.max_steering_radps = param_number(log, "robot_max_r_vel", 1.0);
  b.max_steering_accel = 2.0;
  b.max_turret_radps = b.max_steering_radps;  // the laser turns with the base
  b.max_turret_accel = b.max_steering_accel;
  b.bumper_segments = 0;
  b.angle_resolution_rad = 0.0;
  c.sonar = SonarConfig{};
  c.sonar.count = 0;
  c.ir = IrConfig{};
  c.ir.count = 0;
  const LaserGeometry& g = log.laser;
  c.laser.rays = g.rays;
  c.laser.arc_rad = (g.rays - 1) * g.stride * g.step_rad;
  c.laser.centre_rad = g.start_rad + 0.5 * c.laser.arc_rad;
  c.laser.mount_offset_m = g.mount_offset_m;
  c.laser.min_range_m = 0.01;  // a zero reading is no reading
  c.laser.max_range_m = g.max_range_m;
  return c;
}

}  // namespace magellan::hal::carmen
