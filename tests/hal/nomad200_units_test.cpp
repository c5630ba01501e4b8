#include <catch2/catch.hpp>

#include "hal/geometry.hpp"
#include "hal/nomad200_units.hpp"

using namespace magellan::hal;
using namespace magellan::hal::nomad200;

TEST_CASE("native distances convert both ways", "[unit]") {
  CHECK(metres_to_in10(0.0254) == 10);   // one inch
  CHECK(metres_to_in10(1.0) == 394);     // 39.37 in
  CHECK(metres_to_in10(-0.254) == -100);
  CHECK(in10_to_metres(10) == Approx(0.0254));
  CHECK(in10_to_metres(2550) == Approx(6.477));  // 255 in, the sonar's max
  for (std::int32_t v : {-123456, -1, 0, 1, 7, 2550, 99999})
    CHECK(metres_to_in10(in10_to_metres(v)) == v);
  // Quantisation error is at most half a tenth of an inch.
  for (double m = -3.0; m < 3.0; m += 0.0137)
    CHECK(std::abs(in10_to_metres(metres_to_in10(m)) - m) <= 0.5 * kMetresPerIn10 + 1e-12);
}

TEST_CASE("native angles convert both ways and wrap", "[unit]") {
  CHECK(radians_to_deg10(kPi) == 1800);
  CHECK(radians_to_deg10(-kPi / 2) == -900);
  CHECK(deg10_to_radians(900) == Approx(kPi / 2));
  CHECK(wrap_deg10(3600) == 0);
  CHECK(wrap_deg10(-1) == 3599);
  CHECK(wrap_deg10(7250) == 50);
  for (std::int32_t v : {-3599, -900, 0, 1, 1799, 3599})
    CHECK(radians_to_deg10(deg10_to_radians(v)) == v);
}

TEST_CASE("a sensor frame survives the native round trip within quantisation", "[unit]") {
  SensorFrame f;
  f.timestamp_us = 123456789;
  f.sequence = 42;
  for (int i = 0; i < kSonarCount; ++i) f.sonar_range_m[i] = 0.5f + 0.3f * i;
  f.sonar_fresh = 0xFFFF;
  for (int i = 0; i < kIrCount; ++i) f.ir_range_m[i] = 0.1f + 0.02f * i;
  f.laser_count = 21;
  for (int i = 0; i < 21; ++i) f.laser_range_m[i] = 2.0f + 0.01f * i;
  f.laser_turret_rad = 1.0;
  f.encoder_x_m = 12.345;
  f.encoder_y_m = -6.789;
  f.encoder_steering_rad = 5.5;
  f.encoder_turret_rad = 0.25;
  f.bumpers = 0x5;

  const SensorFrame g = to_sensor_frame(to_native(f));
  CHECK(g.timestamp_us == f.timestamp_us);
  CHECK(g.sequence == f.sequence);
  CHECK(g.bumpers == f.bumpers);
  CHECK(g.laser_count == f.laser_count);
  const double dq = 0.5 * kMetresPerIn10 + 1e-6, aq = 0.5 * kRadPerDeg10 + 1e-9;
  for (int i = 0; i < kSonarCount; ++i) CHECK(std::abs(g.sonar_range_m[i] - f.sonar_range_m[i]) <= dq);
  for (int i = 0; i < kIrCount; ++i) CHECK(std::abs(g.ir_range_m[i] - f.ir_range_m[i]) <= dq);
  for (int i = 0; i < 21; ++i) CHECK(std::abs(g.laser_range_m[i] - f.laser_range_m[i]) <= dq);
  CHECK(std::abs(g.encoder_x_m - f.encoder_x_m) <= dq);
  CHECK(std::abs(g.encoder_y_m - f.encoder_y_m) <= dq);
  CHECK(std::abs(g.encoder_steering_rad - f.encoder_steering_rad) <= aq);
  CHECK(std::abs(g.laser_turret_rad - f.laser_turret_rad) <= aq);
  // A second trip changes nothing: the values are now exactly representable.
  const SensorFrame h = to_sensor_frame(to_native(g));
  CHECK(h.encoder_x_m == g.encoder_x_m);
  CHECK(h.sonar_range_m == g.sonar_range_m);
}

TEST_CASE("a command survives the native round trip within quantisation", "[unit]") {
  CommandFrame c;
  c.translation_mps = 0.3;
  c.steering_radps = -0.5;
  c.turret_radps = 1.2;
  c.define_position = true;
  c.define_x_m = 3.0;
  c.define_y_m = -1.5;
  c.define_angle = true;
  c.define_steering_rad = 6.0;
  c.define_turret_rad = 0.1;
  const NativeCommand n = to_native(c);
  CHECK(n.translation_in10ps == 118);  // 0.3 m/s = 11.8 in/s
  CHECK(n.steering_deg10ps == -286);   // -28.6 deg/s
  const CommandFrame d = to_command_frame(n);
  CHECK(d.define_position);
  CHECK(d.define_angle);
  CHECK(d.translation_mps == Approx(0.3).margin(0.5 * kMetresPerIn10));
  CHECK(d.turret_radps == Approx(1.2).margin(0.5 * kRadPerDeg10));
  CHECK(d.define_x_m == Approx(3.0).margin(0.5 * kMetresPerIn10));
  CHECK(d.define_steering_rad == Approx(6.0).margin(0.5 * kRadPerDeg10));
}
