#include <catch2/catch.hpp>

#include <cmath>

#include "controller/motion/goto_pose.hpp"
#include "controller/motion/odometry.hpp"
#include "hal/io/robot_config_file.hpp"
#include "hal/robot_config.hpp"

using namespace magellan;
using controller::motion::GoToPose;
using controller::motion::MotionMode;
using controller::motion::MotionOptions;
using controller::motion::MotionOutcome;
using controller::motion::OdometryState;

TEST_CASE("a robot hemmed in front and behind gives its goal up instead of waiting for ever",
          "[unit]") {
  // Bumped in front, it backs off; something behind stops it (the odometry does not move and
  // the bumpers stay pressed). Each backing gives up after backoff_timeout_s and the robot
  // tries again, so the bump budget runs out long before the goal's timeout.
  const MotionOptions o;
  GoToPose g(o, hal::io::default_robot_config().base);
  g.start({3.0, 0.0, 0.0}, false, 0);
  OdometryState odo;
  int bumps = 0, backing_ticks = 0;
  MotionOutcome outcome = MotionOutcome::kNone;
  double failed_at_s = -1.0;
  for (int k = 1; k <= 2000 && failed_at_s < 0.0; ++k) {
    odo.timestamp_us = static_cast<std::uint64_t>(k) * 100000;
    g.step(odo, 1u, &outcome);
    bumps += outcome == MotionOutcome::kBumped;
    backing_ticks += g.mode() == MotionMode::kBackingOff;
    if (outcome == MotionOutcome::kBlocked) failed_at_s = k * 0.1;
  }
  REQUIRE(failed_at_s > 0.0);
  CHECK(bumps == o.max_bumps_per_goal);
  CHECK(failed_at_s < o.goal_timeout_s / 2);
  // Every bump backed for about the timeout.
  CHECK(backing_ticks >= o.max_bumps_per_goal * static_cast<int>(o.backoff_timeout_s / 0.1) - 1);
  CHECK(g.mode() == MotionMode::kIdle);
}

TEST_CASE("a contact behind the robot is no bump, and it ends a backing off", "[unit]") {
  // A robot that turned in place beside a wall touches it behind: it drives away from it.
  // Backing off into it again and again (the contact stays pressed until the robot moves)
  // would keep it there.
  const MotionOptions o;
  const hal::BaseConfig base = hal::io::default_robot_config().base;
  REQUIRE(base.bumper_segments >= 4);
  const std::uint32_t behind = 1u << (base.bumper_segments / 2);
  const std::uint32_t ahead = 1u;
  GoToPose g(o, base);
  g.start({3.0, 0.0, 0.0}, false, 0);
  OdometryState odo;
  odo.timestamp_us = 100000;
  MotionOutcome outcome = MotionOutcome::kNone;
  controller::motion::Velocities v = g.step(odo, behind, &outcome);
  CHECK(outcome == MotionOutcome::kNone);
  CHECK(g.mode() == MotionMode::kDriving);
  CHECK(v.translation_mps > 0.0);
  // A contact ahead is a bump: the robot backs off ...
  odo.timestamp_us = 200000;
  v = g.step(odo, ahead, &outcome);
  CHECK(outcome == MotionOutcome::kBumped);
  CHECK(g.mode() == MotionMode::kBackingOff);
  CHECK(v.translation_mps < 0.0);
  odo.timestamp_us = 300000;
  g.step(odo, 0u, &outcome);
  CHECK(g.mode() == MotionMode::kBackingOff);
  // ... until it backs into something, and then drives on at once.
  odo.timestamp_us = 400000;
  v = g.step(odo, behind, &outcome);
  CHECK(g.mode() == MotionMode::kDriving);
  CHECK(v.translation_mps > 0.0);
  CHECK(g.bumps() == 1);
}

TEST_CASE("odometry scales the encoders' displacement and a definition brings them together",
          "[unit]") {
  using controller::motion::Odometry;
  Odometry o;
  hal::SensorFrame f;
  f.encoder_x_m = 1.0;
  f.encoder_y_m = 2.0;
  f.encoder_steering_rad = 0.5;
  o.update(f);
  // Scale 1: the pose is the encoders' pose.
  f.encoder_x_m = 1.5;
  f.timestamp_us = 100000;
  o.update(f);
  CHECK(o.state().pose.x == 1.5);
  CHECK(o.state().distance_m == Approx(0.5));
  // Scale 1.03: each displacement counts 3 % more; the heading stays the encoders'.
  o.set_translation_scale(1.03);
  f.encoder_x_m = 2.5;
  f.encoder_y_m = 3.0;
  f.encoder_steering_rad = 0.7;
  f.timestamp_us = 200000;
  o.update(f);
  CHECK(o.state().pose.x == Approx(1.5 + 1.03));
  CHECK(o.state().pose.y == Approx(2.0 + 1.03));
  CHECK(o.state().pose.theta == Approx(0.7));
  CHECK(o.state().distance_m == Approx(0.5 + 1.03 * std::sqrt(2.0)));
  // A definition sets the encoders to the pose; from there the scaled motion goes on.
  o.expect_definition({4.0, 5.0, 0.7}, 0.0);
  f.encoder_x_m = 4.1;  // the defined pose plus this period's motion
  f.encoder_y_m = 5.0;
  f.timestamp_us = 300000;
  o.update(f);
  CHECK(o.state().pose.x == 4.1);
  f.encoder_x_m = 5.1;
  f.timestamp_us = 400000;
  o.update(f);
  CHECK(o.state().pose.x == Approx(4.1 + 1.03));
}
