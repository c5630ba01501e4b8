#include <catch2/catch.hpp>

#include "hal/nomad200_units.hpp"
#include "tests/support/sim_test_util.hpp"

using namespace magellan;
using namespace magellan::hal::sim;
using namespace magellan::hal::sim::test;
namespace nomad = magellan::hal::nomad200;

TEST_CASE("translation ramps at the acceleration limit and never exceeds the speed limit", "[unit]") {
  const auto r = robot();
  Simulator sim(empty_world(), r, SimConfig{}, 1);
  const double step = r.base.max_translation_accel * r.period_s();
  double prev = 0.0;
  for (int k = 1; k <= 30; ++k) {
    sim.write(drive(5.0));  // far beyond the limit
    sim.advance();
    const double v = sim.truth().translation_mps;
    CHECK(v == Approx(std::min(k * step, r.base.max_translation_mps)).margin(1e-12));
    CHECK(v <= r.base.max_translation_mps);
    CHECK(v - prev <= step + 1e-12);
    prev = v;
  }
  CHECK(sim.truth().translation_mps == Approx(r.base.max_translation_mps));
  // Travel along the steering heading (0: world +x); the encoders count the same ideal path.
  CHECK(sim.truth().pose.y == Approx(0.0).margin(1e-12));
  const double t_ramp = r.base.max_translation_mps / r.base.max_translation_accel;
  const double expected = 0.5 * r.base.max_translation_mps * t_ramp + r.base.max_translation_mps * (3.0 - t_ramp);
  CHECK(sim.truth().pose.x == Approx(expected).margin(1e-9));
  CHECK(sim.read().encoder_x_m == Approx(expected).margin(0.5 * nomad::kMetresPerIn10 + 1e-9));
  CHECK(sim.stats().distance_m == Approx(expected).margin(1e-9));
  // Braking follows the same limit, backwards.
  sim.write(drive(-5.0));
  sim.advance();
  CHECK(sim.truth().translation_mps == Approx(r.base.max_translation_mps - step));
}

TEST_CASE("steering and turret rates are limited in rate and acceleration", "[unit]") {
  const auto r = robot();
  Simulator sim(empty_world(), r, SimConfig{}, 1);
  const double ws = r.base.max_steering_accel * r.period_s();
  const double wt = r.base.max_turret_accel * r.period_s();
  for (int k = 1; k <= 20; ++k) {
    sim.write(drive(0.0, 10.0, -10.0));
    sim.advance();
    CHECK(sim.truth().steering_radps == Approx(std::min(k * ws, r.base.max_steering_radps)));
    CHECK(sim.truth().turret_radps == Approx(-std::min(k * wt, r.base.max_turret_radps)));
  }
  // In place: no translation, the steering and the turret turned independently.
  CHECK(sim.truth().pose.x == 0.0);
  CHECK(sim.truth().pose.y == 0.0);
  const double t_s = r.base.max_steering_radps / r.base.max_steering_accel;
  const double steer = 0.5 * r.base.max_steering_radps * t_s + r.base.max_steering_radps * (2.0 - t_s);
  const double t_t = r.base.max_turret_radps / r.base.max_turret_accel;
  const double turret = -(0.5 * r.base.max_turret_radps * t_t + r.base.max_turret_radps * (2.0 - t_t));
  CHECK(sim.truth().pose.theta == Approx(hal::wrap_angle(steer)));
  CHECK(sim.truth().turret_rad == Approx(hal::wrap_angle(turret)));
  CHECK(sim.read().encoder_steering_rad == Approx(hal::wrap_angle_positive(steer)).margin(0.001));
  CHECK(sim.read().encoder_turret_rad == Approx(hal::wrap_angle_positive(turret)).margin(0.001));
}

TEST_CASE("commands and readings pass through the native 0.1 in / 0.1 deg units", "[unit]") {
  const auto r = robot();
  Simulator sim(empty_world(), r, SimConfig{}, 1);
  run(sim, drive(0.1, 0.1, 0.0), 20);
  // 0.1 m/s is 39.37 in10/s: the robot takes 39; 0.1 rad/s is 57.3 deg10/s: it takes 57.
  CHECK(sim.truth().translation_mps == nomad::in10_to_metres(39));
  CHECK(sim.truth().steering_radps == nomad::deg10_to_radians(57));
  const auto& f = sim.read();
  CHECK(f.encoder_x_m == nomad::in10_to_metres(nomad::metres_to_in10(f.encoder_x_m)));
  CHECK(f.encoder_y_m == nomad::in10_to_metres(nomad::metres_to_in10(f.encoder_y_m)));
  CHECK(f.encoder_steering_rad == nomad::deg10_to_radians(nomad::radians_to_deg10(f.encoder_steering_rad)));
  for (int i = 0; i < 16; ++i)
    CHECK(f.sonar_range_m[static_cast<std::size_t>(i)] ==
          static_cast<float>(nomad::in10_to_metres(nomad::metres_to_in10(f.sonar_range_m[static_cast<std::size_t>(i)]))));
  // The frame is exactly what the native readings convert to.
  const auto back = nomad::to_sensor_frame(nomad::to_native(f));
  CHECK(back.encoder_x_m == f.encoder_x_m);
  CHECK(back.encoder_steering_rad == f.encoder_steering_rad);
  CHECK(back.sonar_range_m == f.sonar_range_m);
  CHECK(f.timestamp_us == 20 * r.period_us);
  CHECK(f.sequence == 20);
  CHECK(sim.now_us() == 20 * r.period_us);
}

TEST_CASE("define_position and define_angle set the encoders at the start of the next period", "[unit]") {
  const auto r = robot();
  Simulator sim(empty_world(), r, SimConfig{}, 1);
  run(sim, drive(0.3, 0.2, 0.4), 15);
  const Truth before = sim.truth();
  hal::CommandFrame c = drive(0.0, 0.0, 0.0);
  c.define_position = true;
  c.define_x_m = 1.2345;
  c.define_y_m = -0.5;
  c.define_angle = true;
  c.define_steering_rad = 1.0;
  c.define_turret_rad = 4.0;
  sim.write(c);
  // Nothing changes until the period runs.
  CHECK(sim.read().encoder_x_m != Approx(nomad::in10_to_metres(nomad::metres_to_in10(1.2345))));
  // Stop first so the defined values are not moved on.
  for (int k = 0; k < 10 && (sim.truth().translation_mps != 0.0 || sim.truth().steering_radps != 0.0 ||
                              sim.truth().turret_radps != 0.0); ++k) {
    sim.write(drive(0.0));
    sim.advance();
  }
  REQUIRE(sim.truth().translation_mps == 0.0);
  sim.write(c);
  sim.advance();
  const hal::SensorFrame f = sim.read();
  CHECK(f.encoder_x_m == nomad::in10_to_metres(nomad::metres_to_in10(1.2345)));
  CHECK(f.encoder_y_m == nomad::in10_to_metres(nomad::metres_to_in10(-0.5)));
  CHECK(f.encoder_steering_rad == nomad::deg10_to_radians(nomad::radians_to_deg10(1.0)));
  CHECK(f.encoder_turret_rad == nomad::deg10_to_radians(nomad::radians_to_deg10(4.0)));
  // The truth does not move when the encoders are redefined.
  CHECK(sim.truth().pose.x != Approx(1.2345));
  CHECK(std::abs(sim.truth().pose.x - before.pose.x) < 0.2);
  // A definition is applied once; driving on counts from the defined values.
  run(sim, drive(0.2), 10);
  const double d = sim.read().encoder_x_m - f.encoder_x_m;
  const double e = sim.read().encoder_y_m - f.encoder_y_m;
  // Travel along the defined steering angle of 1.0 rad.
  CHECK(std::atan2(e, d) == Approx(nomad::deg10_to_radians(573)).margin(0.01));
  CHECK(std::hypot(d, e) > 0.1);
}

TEST_CASE("redefining the encoders again and again keeps the turret's angle on the base", "[unit]") {
  const auto r = robot();
  Simulator sim(empty_world(), r, SimConfig{}, 1);
  auto relative_error_deg = [&] {
    const hal::SensorFrame& f = sim.read();
    const double enc = hal::wrap_angle(f.encoder_turret_rad - f.encoder_steering_rad);
    const double tru = hal::wrap_angle(sim.truth().turret_rad - sim.truth().pose.theta);
    return hal::rad_to_deg(hal::wrap_angle(enc - tru));
  };
  double worst = 0.0;
  for (int k = 0; k < 3000; ++k) {
    // Turning and scanning at rates that leave the encoders between counts.
    hal::CommandFrame c = drive(0.2, hal::deg_to_rad(7.3), hal::deg_to_rad(41.7));
    if (k % 7 == 6) {
      // As localization does: both angles moved by the same correction, the turret's angle on
      // the base as the encoders read it.
      const hal::SensorFrame& f = sim.read();
      c.define_angle = true;
      c.define_steering_rad = f.encoder_steering_rad + hal::deg_to_rad(0.3);
      c.define_turret_rad = f.encoder_turret_rad + hal::deg_to_rad(0.3);
    }
    sim.write(c);
    sim.advance();
    worst = std::max(worst, std::abs(relative_error_deg()));
  }
  // Within what reading the two encoders can lose (a count each), after 428 definitions.
  CHECK(worst <= 0.1 + 1e-9);
}

TEST_CASE("place_robot sets the truth and stops the robot, encoders keep counting", "[unit]") {
  Simulator sim(box_world(8, 8), robot(), SimConfig{}, 1);
  run(sim, drive(0.4), 10);
  const double enc = sim.read().encoder_x_m;
  sim.place_robot({2.0, 3.0, 1.0}, hal::kPi / 2);
  CHECK(sim.truth().pose.x == 2.0);
  CHECK(sim.truth().pose.theta == 1.0);
  CHECK(sim.truth().turret_rad == hal::kPi / 2);
  CHECK(sim.truth().translation_mps == 0.0);
  CHECK(sim.read().encoder_x_m == enc);
  // Fresh readings at the new pose: sonar 0 looks straight at the north wall (y = 8).
  CHECK(sim.read().sonar_range_m[0] == Approx(5.0 - robot().sonar.mount_radius_m).margin(0.002));
}
