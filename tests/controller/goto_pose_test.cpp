#include <catch2/catch.hpp>

#include "controller/core/goto_pose.hpp"
#include "hal/robot_config.hpp"

using namespace magellan;
using controller::core::GoToPose;
using controller::core::MotionMode;
using controller::core::MotionOptions;
using controller::core::MotionOutcome;
using controller::core::OdometryState;

TEST_CASE("a robot hemmed in front and behind gives its goal up instead of waiting for ever",
          "[unit]") {
  // Bumped in front, it backs off; something behind stops it (the odometry does not move and
  // the bumpers stay pressed). Each backing gives up after backoff_timeout_s and the robot
  // tries again, so the bump budget runs out long before the goal's timeout.
  const MotionOptions o;
  GoToPose g(o, hal::default_robot_config().base);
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
