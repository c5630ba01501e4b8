#include "hal/replay/frame_codec.hpp"

namespace magellan::hal::replay {

void encode(ByteWriter& w, const SensorFrame& f) {
  w.u64(f.timestamp_us);
  w.u32(f.sequence);
  for (const float r : f.sonar_range_m) w.f32(r);
  w.u16(f.sonar_fresh);
  for (const float r : f.ir_range_m) w.f32(r);
  w.u16(f.ir_fresh);
  const std::uint16_t n = f.laser_count <= kMaxLaserRays ? f.laser_count : kMaxLaserRays;
  w.u16(n);
  for (std::uint16_t i = 0; i < n; ++i) w.f32(f.laser_range_m[i]);
  w.f64(f.laser_turret_rad);
  w.f64(f.encoder_x_m);
  w.f64(f.encoder_y_m);
  w.f64(f.encoder_steering_rad);
  w.f64(f.encoder_turret_rad);
  w.u32(f.bumpers);
}

void encode(ByteWriter& w, const CommandFrame& c) {
  w.u64(c.timestamp_us);
  w.f64(c.translation_mps);
  w.f64(c.steering_radps);
  w.f64(c.turret_radps);
  w.u8(static_cast<std::uint8_t>((c.define_position ? 1 : 0) | (c.define_angle ? 2 : 0)));
  w.f64(c.define_x_m);
  w.f64(c.define_y_m);
  w.f64(c.define_steering_rad);
  w.f64(c.define_turret_rad);
}

SensorFrame decode_sensor_frame(ByteReader& r) {
  SensorFrame f;
  f.timestamp_us = r.u64("sensor_frame.timestamp_us");
  f.sequence = r.u32("sensor_frame.sequence");
  for (float& v : f.sonar_range_m) v = r.f32("sensor_frame.sonar_range_m");
  f.sonar_fresh = r.u16("sensor_frame.sonar_fresh");
  for (float& v : f.ir_range_m) v = r.f32("sensor_frame.ir_range_m");
  f.ir_fresh = r.u16("sensor_frame.ir_fresh");
  f.laser_count = r.u16("sensor_frame.laser_count");
  if (f.laser_count > kMaxLaserRays)
    r.fail("sensor_frame.laser_count", "is " + std::to_string(f.laser_count) + ", more than the " +
                                           std::to_string(kMaxLaserRays) + " rays a frame holds");
  for (std::uint16_t i = 0; i < f.laser_count; ++i) f.laser_range_m[i] = r.f32("sensor_frame.laser_range_m");
  f.laser_turret_rad = r.f64("sensor_frame.laser_turret_rad");
  f.encoder_x_m = r.f64("sensor_frame.encoder_x_m");
  f.encoder_y_m = r.f64("sensor_frame.encoder_y_m");
  f.encoder_steering_rad = r.f64("sensor_frame.encoder_steering_rad");
  f.encoder_turret_rad = r.f64("sensor_frame.encoder_turret_rad");
  f.bumpers = r.u32("sensor_frame.bumpers");
  return f;
}

CommandFrame decode_command_frame(ByteReader& r) {
  CommandFrame c;
  c.timestamp_us = r.u64("command_frame.timestamp_us");
  c.translation_mps = r.f64("command_frame.translation_mps");
  c.steering_radps = r.f64("command_frame.steering_radps");
  c.turret_radps = r.f64("command_frame.turret_radps");
  const std::uint8_t flags = r.u8("command_frame.flags");
  if (flags > 3) r.fail("command_frame.flags", "is " + std::to_string(flags) + ", only bits 0 and 1 may be set");
  c.define_position = flags & 1;
  c.define_angle = flags & 2;
  c.define_x_m = r.f64("command_frame.define_x_m");
  c.define_y_m = r.f64("command_frame.define_y_m");
  c.define_steering_rad = r.f64("command_frame.define_steering_rad");
  c.define_turret_rad = r.f64("command_frame.define_turret_rad");
  return c;
}

}  // namespace magellan::hal::replay
