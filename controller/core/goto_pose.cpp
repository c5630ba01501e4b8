#include "controller/core/goto_pose.hpp"

#include <algorithm>
#include <cmath>

namespace magellan::controller::core {

GoToPose::GoToPose(const MotionOptions& options, const hal::BaseConfig& base)
    : opt_(options), base_(base) {}

void GoToPose::start(const hal::Pose2& goal, bool use_heading, std::uint64_t now_us) {
  goal_ = goal;
  use_heading_ = use_heading;
  started_us_ = now_us;
  bumps_ = 0;
  mode_ = MotionMode::kDriving;
}

void GoToPose::stop() { mode_ = MotionMode::kIdle; }

double GoToPose::limit(double v, double max) const { return std::clamp(v, -max, max); }

double GoToPose::turret_follow(const OdometryState& odo) const {
  // Keep the turret (and its sensors) looking where the base travels.
  const double err = hal::wrap_angle(odo.pose.theta - odo.turret_rad);
  return limit(opt_.turret_gain * err, base_.max_turret_radps);
}

Velocities GoToPose::step(const OdometryState& odo, std::uint32_t bumpers, MotionOutcome* outcome) {
  *outcome = MotionOutcome::kNone;
  Velocities v;
  if (mode_ == MotionMode::kIdle) return v;

  const double elapsed_s = static_cast<double>(odo.timestamp_us - started_us_) * 1e-6;
  if (elapsed_s > opt_.goal_timeout_s) {
    mode_ = MotionMode::kIdle;
    *outcome = MotionOutcome::kTimedOut;
    return v;
  }

  if (bumpers != 0 && mode_ != MotionMode::kBackingOff) {
    ++bumps_;
    if (bumps_ > opt_.max_bumps_per_goal) {
      mode_ = MotionMode::kIdle;
      *outcome = MotionOutcome::kBlocked;
      return v;
    }
    mode_ = MotionMode::kBackingOff;
    backoff_from_ = odo.pose.translation();
    backoff_started_us_ = odo.timestamp_us;
    *outcome = MotionOutcome::kBumped;
  }

  if (mode_ == MotionMode::kBackingOff) {
    const double backed = (odo.pose.translation() - backoff_from_).norm();
    const double backing_s = static_cast<double>(odo.timestamp_us - backoff_started_us_) * 1e-6;
    if (backed >= opt_.backoff_distance_m || backing_s > opt_.backoff_timeout_s) {
      mode_ = MotionMode::kDriving;
    } else {
      v.translation_mps = -opt_.backoff_speed_mps;
      v.turret_radps = turret_follow(odo);
      return v;
    }
  }

  const hal::Vec2 to_goal = goal_.translation() - odo.pose.translation();
  const double dist = to_goal.norm();
  if (mode_ == MotionMode::kDriving && dist <= opt_.arrive_tolerance_m) {
    mode_ = use_heading_ ? MotionMode::kFinalTurn : MotionMode::kIdle;
    if (!use_heading_) {
      *outcome = MotionOutcome::kReached;
      return v;
    }
  }

  if (mode_ == MotionMode::kFinalTurn) {
    const double err = hal::wrap_angle(goal_.theta - odo.pose.theta);
    const double turret_err = hal::wrap_angle(goal_.theta - odo.turret_rad);
    if (std::abs(err) <= opt_.heading_tolerance_rad &&
        std::abs(turret_err) <= opt_.heading_tolerance_rad) {
      mode_ = MotionMode::kIdle;
      *outcome = MotionOutcome::kReached;
      return v;
    }
    v.steering_radps = limit(opt_.steering_gain * err, base_.max_steering_radps);
    v.turret_radps = limit(opt_.turret_gain * turret_err, base_.max_turret_radps);
    return v;
  }

  // Driving: steer at the goal, translate when roughly facing it.
  const double bearing = std::atan2(to_goal.y, to_goal.x);
  const double err = hal::wrap_angle(bearing - odo.pose.theta);
  v.steering_radps = limit(opt_.steering_gain * err, base_.max_steering_radps);
  if (std::abs(err) < opt_.turn_in_place_rad) {
    const double ramp = opt_.slow_down_distance_m > 0 ? dist / opt_.slow_down_distance_m : 1.0;
    const double speed = std::max(opt_.creep_speed_mps, opt_.cruise_speed_mps * std::min(1.0, ramp));
    // Do not overshoot the goal within one period of braking distance.
    v.translation_mps = limit(speed * std::cos(err), base_.max_translation_mps);
  }
  v.turret_radps = turret_follow(odo);
  return v;
}

}  // namespace magellan::controller::core
