#include "hal/io/robot_config_file.hpp"


#include "hal/io/embedded_files.hpp"
#include "hal/io/input_file.hpp"
#include "hal/io/toml_reader.hpp"

namespace magellan::hal::io {

RobotConfig parse_robot_config(std::string_view text, const std::string& source) {
  TomlReader r(text, source);
  const toml::table& root = r.root();
  r.only_keys(root, {"name", "period_s", "base", "sonar", "ir", "laser", "sim"}, "the robot file");
  RobotConfig c;
  c.name = r.string_or(root, "name", "robot");
  c.period_us = static_cast<std::uint64_t>(r.number_in_or(root, "period_s", 0.001, 10.0, 0.1) * 1e6 + 0.5);

  const toml::table& b = r.table(root, "base");
  c.base.radius_m = r.number_in(b, "radius_m", 0.01, 5.0);
  c.base.max_translation_mps = r.number_in(b, "max_translation_mps", 0.01, 10.0);
  c.base.max_translation_accel = r.number_in(b, "max_translation_accel", 0.01, 100.0);
  c.base.max_steering_radps = deg_to_rad(r.number_in(b, "max_steering_dps", 1.0, 3600.0));
  c.base.max_steering_accel = deg_to_rad(r.number_in(b, "max_steering_accel_dps2", 1.0, 36000.0));
  c.base.max_turret_radps = deg_to_rad(r.number_in(b, "max_turret_dps", 1.0, 3600.0));
  c.base.max_turret_accel = deg_to_rad(r.number_in(b, "max_turret_accel_dps2", 1.0, 36000.0));
  c.base.bumper_segments = static_cast<int>(r.integer_in(b, "bumper_segments", 1, 32));
  c.base.angle_resolution_rad = deg_to_rad(r.number_in_or(b, "angle_resolution_deg", 0.0, 10.0, 0.0));

  const toml::table& s = r.table(root, "sonar");
  c.sonar.count = static_cast<int>(r.integer_in(s, "count", 1, kSonarCount));
  c.sonar.first_angle_rad = deg_to_rad(r.number_in(s, "first_angle_deg", -360.0, 360.0));
  c.sonar.spacing_rad = deg_to_rad(r.number_in(s, "spacing_deg", 0.0, 360.0));
  c.sonar.mount_radius_m = r.number_in(s, "mount_radius_m", 0.0, 5.0);
  c.sonar.min_range_m = r.number_in(s, "min_range_m", 0.0, 100.0);
  c.sonar.max_range_m = r.number_in(s, "max_range_m", 0.1, 100.0);
  c.sonar.cone_rad = deg_to_rad(r.number_in(s, "cone_deg", 0.0, 90.0));
  if (c.sonar.min_range_m >= c.sonar.max_range_m)
    r.fail(s.get("min_range_m"), "sonar 'min_range_m' must be below 'max_range_m'");

  const toml::table& ir = r.table(root, "ir");
  c.ir.count = static_cast<int>(r.integer_in(ir, "count", 1, kIrCount));
  c.ir.first_angle_rad = deg_to_rad(r.number_in(ir, "first_angle_deg", -360.0, 360.0));
  c.ir.spacing_rad = deg_to_rad(r.number_in(ir, "spacing_deg", 0.0, 360.0));
  c.ir.mount_radius_m = r.number_in(ir, "mount_radius_m", 0.0, 5.0);
  c.ir.max_range_m = r.number_in(ir, "max_range_m", 0.01, 10.0);
  c.ir.beam_rad = deg_to_rad(r.number_in(ir, "beam_deg", 0.0, 45.0));

  const toml::table& l = r.table(root, "laser");
  c.laser.rays = static_cast<int>(r.integer_in(l, "rays", 1, kMaxLaserRays));
  c.laser.arc_rad = deg_to_rad(r.number_in(l, "arc_deg", 0.0, 360.0));
  c.laser.mount_offset_m = r.number_in(l, "mount_offset_m", -5.0, 5.0);
  c.laser.min_range_m = r.number_in(l, "min_range_m", 0.0, 100.0);
  c.laser.max_range_m = r.number_in(l, "max_range_m", 0.1, 100.0);
  if (c.laser.min_range_m >= c.laser.max_range_m)
    r.fail(l.get("min_range_m"), "laser 'min_range_m' must be below 'max_range_m'");
  return c;
}

RobotConfig load_robot_config(const std::string& path) {
  return parse_robot_config(read_input_file(path, kMaxRobotConfigBytes, "robot configuration file"), path);
}

RobotConfig default_robot_config() {
  static const char* kPath = "assets/robot/nomad200.toml";
  const auto text = find_embedded(kPath);
  if (!text) throw ConfigError(kPath, 0, "built-in robot configuration missing from this build");
  return parse_robot_config(*text, kPath);
}

}  // namespace magellan::hal::io
