// The skeleton motion behaviour: drive a synchro-drive base to a pose in a straight line,
// turning in place when the heading error is large, slowing near the goal, backing off after
// a bump. Reactive behaviours with arbitration replace it for navigation (paper 2.5).
#pragma once

#include <cstdint>

#include "controller/base/option_check.hpp"
#include "controller/motion/odometry.hpp"
#include "hal/frames.hpp"
#include "hal/robot_config.hpp"

namespace magellan::controller::motion {

struct MotionOptions {
  double cruise_speed_mps = 0.40;       // translation speed on open floor
  double creep_speed_mps = 0.05;        // slowest approach speed near a goal
  double slow_down_distance_m = 0.60;   // start slowing this far from the goal
  double arrive_tolerance_m = 0.05;     // goal reached inside this distance
  double heading_tolerance_rad = 0.02;  // final heading reached inside this error
  double turn_in_place_rad = 0.50;      // steering error above which the robot stops to turn
  double steering_gain = 2.5;           // steering rate per rad of heading error (1/s)
  double turret_gain = 3.0;             // turret rate per rad of turret-to-steering error (1/s)
  double goal_timeout_s = 180.0;        // a goal not reached in this time fails
  double backoff_distance_m = 0.20;     // how far to back away after a bump
  double backoff_speed_mps = 0.10;      // backing speed
  double backoff_timeout_s = 4.0;       // backing that has not got clear by then (something
                                        // behind the robot) ends, and driving resumes
  int max_bumps_per_goal = 6;           // a goal fails after this many bumps
};


// Limits of every field (base::OptionCheck).
void check(const MotionOptions& o, const base::OptionCheck& c);

enum class MotionMode : std::uint8_t { kIdle, kDriving, kFinalTurn, kBackingOff };

enum class MotionOutcome : std::uint8_t { kNone, kReached, kTimedOut, kBumped, kBlocked };

struct Velocities {
  double translation_mps = 0.0;
  double steering_radps = 0.0;
  double turret_radps = 0.0;
};

class GoToPose {
 public:
  GoToPose(const MotionOptions& options, const hal::BaseConfig& base);

  void start(const hal::Pose2& goal, bool use_heading, std::uint64_t now_us);
  void stop();
  // One period: velocities to command and what happened (kBumped is reported once per bump;
  // kBlocked when the bump budget is spent).
  Velocities step(const OdometryState& odo, std::uint32_t bumpers, MotionOutcome* outcome);

  MotionMode mode() const { return mode_; }
  const hal::Pose2& goal() const { return goal_; }
  int bumps() const { return bumps_; }
  std::uint64_t state_hash() const;

 private:
  // The parts of a step: a new bump (true when it spends the last one), backing off (true
  // while it lasts), the final turn on the spot, driving at the goal.
  bool bumped(const OdometryState& odo, std::uint32_t bumpers, MotionOutcome* outcome);
  bool back_off(const OdometryState& odo, std::uint32_t bumpers, Velocities* v);
  Velocities final_turn(const OdometryState& odo, MotionOutcome* outcome);
  Velocities drive(const OdometryState& odo, const hal::Vec2& to_goal) const;
  double limit(double v, double max) const;
  double turret_follow(const OdometryState& odo) const;

  MotionOptions opt_;
  hal::BaseConfig base_;
  MotionMode mode_ = MotionMode::kIdle;
  hal::Pose2 goal_;
  bool use_heading_ = false;
  std::uint64_t started_us_ = 0;
  int bumps_ = 0;
  hal::Vec2 backoff_from_;
  double escape_rad_ = 0.0;  // direction of travel while backing off (odometry frame)
  std::uint64_t backoff_started_us_ = 0;
};

}  // namespace magellan::controller::motion
