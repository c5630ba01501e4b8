#include "hal/nomad200_units.hpp"

#include <cmath>

namespace magellan::hal::nomad200 {

std::int32_t metres_to_in10(double m) {
  return static_cast<std::int32_t>(std::lround(m / kMetresPerIn10));
}
double in10_to_metres(std::int32_t in10) { return in10 * kMetresPerIn10; }
std::int32_t radians_to_deg10(double rad) {
  return static_cast<std::int32_t>(std::lround(rad / kRadPerDeg10));
}
double deg10_to_radians(std::int32_t deg10) { return deg10 * kRadPerDeg10; }
std::int32_t wrap_deg10(std::int32_t d) {
  d %= kDeg10PerTurn;
  return d < 0 ? d + kDeg10PerTurn : d;
}

SensorFrame to_sensor_frame(const NativeReadings& r) {
  SensorFrame f;
  f.timestamp_us = r.timestamp_us;
  f.sequence = r.sequence;
  for (int i = 0; i < kSonarCount; ++i) f.sonar_range_m[i] = static_cast<float>(in10_to_metres(r.sonar_in10[i]));
  f.sonar_fresh = r.sonar_fresh;
  for (int i = 0; i < kIrCount; ++i) f.ir_range_m[i] = static_cast<float>(in10_to_metres(r.ir_in10[i]));
  f.ir_fresh = r.ir_fresh;
  f.laser_count = r.laser_count;
  for (int i = 0; i < r.laser_count && i < kMaxLaserRays; ++i)
    f.laser_range_m[i] = static_cast<float>(in10_to_metres(r.laser_in10[i]));
  f.laser_turret_rad = deg10_to_radians(wrap_deg10(r.laser_turret_deg10));
  f.encoder_x_m = in10_to_metres(r.x_in10);
  f.encoder_y_m = in10_to_metres(r.y_in10);
  f.encoder_steering_rad = deg10_to_radians(wrap_deg10(r.steering_deg10));
  f.encoder_turret_rad = deg10_to_radians(wrap_deg10(r.turret_deg10));
  f.bumpers = r.bumpers;
  return f;
}

NativeReadings to_native(const SensorFrame& f) {
  NativeReadings r;
  r.timestamp_us = f.timestamp_us;
  r.sequence = f.sequence;
  for (int i = 0; i < kSonarCount; ++i) r.sonar_in10[i] = metres_to_in10(f.sonar_range_m[i]);
  r.sonar_fresh = f.sonar_fresh;
  for (int i = 0; i < kIrCount; ++i) r.ir_in10[i] = metres_to_in10(f.ir_range_m[i]);
  r.ir_fresh = f.ir_fresh;
  r.laser_count = f.laser_count;
  for (int i = 0; i < f.laser_count && i < kMaxLaserRays; ++i)
    r.laser_in10[i] = metres_to_in10(f.laser_range_m[i]);
  r.laser_turret_deg10 = wrap_deg10(radians_to_deg10(f.laser_turret_rad));
  r.x_in10 = metres_to_in10(f.encoder_x_m);
  r.y_in10 = metres_to_in10(f.encoder_y_m);
  r.steering_deg10 = wrap_deg10(radians_to_deg10(f.encoder_steering_rad));
  r.turret_deg10 = wrap_deg10(radians_to_deg10(f.encoder_turret_rad));
  r.bumpers = f.bumpers;
  return r;
}

NativeCommand to_native(const CommandFrame& c) {
  NativeCommand n;
  n.timestamp_us = c.timestamp_us;
  n.translation_in10ps = metres_to_in10(c.translation_mps);
  n.steering_deg10ps = radians_to_deg10(c.steering_radps);
  n.turret_deg10ps = radians_to_deg10(c.turret_radps);
  n.define_position = c.define_position;
  n.define_x_in10 = metres_to_in10(c.define_x_m);
  n.define_y_in10 = metres_to_in10(c.define_y_m);
  n.define_angle = c.define_angle;
  n.define_steering_deg10 = wrap_deg10(radians_to_deg10(c.define_steering_rad));
  n.define_turret_deg10 = wrap_deg10(radians_to_deg10(c.define_turret_rad));
  return n;
}

CommandFrame to_command_frame(const NativeCommand& n) {
  CommandFrame c;
  c.timestamp_us = n.timestamp_us;
  c.translation_mps = in10_to_metres(n.translation_in10ps);
  c.steering_radps = deg10_to_radians(n.steering_deg10ps);
  c.turret_radps = deg10_to_radians(n.turret_deg10ps);
  c.define_position = n.define_position;
  c.define_x_m = in10_to_metres(n.define_x_in10);
  c.define_y_m = in10_to_metres(n.define_y_in10);
  c.define_angle = n.define_angle;
  c.define_steering_rad = deg10_to_radians(n.define_steering_deg10);
  c.define_turret_rad = deg10_to_radians(n.define_turret_deg10);
  return c;
}

}  // namespace magellan::hal::nomad200
