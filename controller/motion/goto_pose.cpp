#include "controller/motion/goto_pose.hpp"

#include <algorithm>
#include <cmath>

#include "hal/rng.hpp"

namespace magellan::controller::motion {

void check(const MotionOptions& o, const base::OptionCheck& c) {
  c.range("cruise_speed_mps", o.cruise_speed_mps, 0.01, 5.0);
  c.range("creep_speed_mps", o.creep_speed_mps, 0.001, o.cruise_speed_mps);
  c.range("slow_down_distance_m", o.slow_down_distance_m, 0.0, 10.0);
  c.range("arrive_tolerance_m", o.arrive_tolerance_m, 0.001, 1.0);
  c.range("heading_tolerance_rad", o.heading_tolerance_rad, 0.0001, 1.0);
  c.range("turn_in_place_rad", o.turn_in_place_rad, 0.01, 3.2);
  c.range("steering_gain", o.steering_gain, 0.01, 100.0);
  c.range("turret_gain", o.turret_gain, 0.0, 100.0);
  c.range("goal_timeout_s", o.goal_timeout_s, 1.0, 1e6);
  c.range("backoff_distance_m", o.backoff_distance_m, 0.0, 2.0);
  c.range("backoff_speed_mps", o.backoff_speed_mps, 0.01, 2.0);
  c.range("backoff_timeout_s", o.backoff_timeout_s, 0.1, 600.0);
  c.range("max_bumps_per_goal", o.max_bumps_per_goal, 1, 1000);
}

GoToPose::GoToPose(const MotionOptions& options, const hal::BaseConfig& base)
    : opt_(base::validate(options, "motion option")), base_(base) {}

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

namespace {

constexpr double kBackAligned = 0.2;  // rad: steering error within which backing starts

// Bearing of bumper arc k's centre relative to the steering direction (arcs count
// counter-clockwise from the one centred on it).
double arc_bearing(int k, int segments) { return hal::wrap_angle(2.0 * hal::kPi * k / segments); }

// Whether a pressed arc is centred within 90 degrees of `bearing` (relative to the steering),
// the side arcs included: an arc spans bearings on both sides of its centre, and a body
// touching there stalls the wheels that drive along it (a person standing beside the robot
// waits as long as the robot does).
bool contact_towards(std::uint32_t bumpers, int segments, double bearing) {
  for (int k = 0; k < segments && k < 32; ++k)
    if ((bumpers & (1u << k)) != 0 &&
        std::abs(hal::wrap_angle(arc_bearing(k, segments) - bearing)) <= 0.5 * hal::kPi + 1e-9)
      return true;
  return false;
}

// The way out of the pressed arcs, relative to the steering: opposite their mean direction
// (straight back when they cancel out).
double escape_bearing(std::uint32_t bumpers, int segments) {
  double x = 0.0, y = 0.0;
  for (int k = 0; k < segments && k < 32; ++k)
    if ((bumpers & (1u << k)) != 0) {
      x += std::cos(arc_bearing(k, segments));
      y += std::sin(arc_bearing(k, segments));
    }
  return std::hypot(x, y) < 1e-6 ? hal::kPi : std::atan2(-y, -x);
}

}  // namespace

bool GoToPose::bumped(const OdometryState& odo, std::uint32_t bumpers, MotionOutcome* outcome) {
  // Only a contact ahead or beside is a bump: the base drives along its steering direction, so
  // touching something behind (a wall the robot turned away from) does not stop it, and
  // backing off from that contact would push it into what it touches, over and over.
  if (mode_ == MotionMode::kBackingOff || !contact_towards(bumpers, base_.bumper_segments, 0.0)) return false;
  ++bumps_;
  if (bumps_ > opt_.max_bumps_per_goal) {
    mode_ = MotionMode::kIdle;
    *outcome = MotionOutcome::kBlocked;
    return true;
  }
  mode_ = MotionMode::kBackingOff;
  // Away from every pressed arc: wedged between a table's end ahead and a wall beside and
  // behind, straight back pushes into the wall and the wheels stall.
  escape_rad_ = hal::wrap_angle(odo.pose.theta + escape_bearing(bumpers, base_.bumper_segments));
  backoff_from_ = odo.pose.translation();
  backoff_started_us_ = odo.timestamp_us;
  *outcome = MotionOutcome::kBumped;
  return false;
}

bool GoToPose::back_off(const OdometryState& odo, std::uint32_t bumpers, Velocities* v) {
  const double backed = (odo.pose.translation() - backoff_from_).norm();
  const double backing_s = static_cast<double>(odo.timestamp_us - backoff_started_us_) * 1e-6;
  const double towards = hal::wrap_angle(escape_rad_ - odo.pose.theta);
  if (backed >= opt_.backoff_distance_m || backing_s > opt_.backoff_timeout_s ||
      contact_towards(bumpers, base_.bumper_segments, towards)) {  // backed into something
    mode_ = MotionMode::kDriving;
    return false;
  }
  // Backing along the escape: the wheels point the opposite way, turned in place first.
  const double err = hal::wrap_angle(towards - hal::kPi);
  v->steering_radps = limit(opt_.steering_gain * err, base_.max_steering_radps);
  if (std::abs(err) < kBackAligned) v->translation_mps = -opt_.backoff_speed_mps;
  v->turret_radps = turret_follow(odo);
  return true;
}

Velocities GoToPose::final_turn(const OdometryState& odo, MotionOutcome* outcome) {
  Velocities v;
  const double err = hal::wrap_angle(goal_.theta - odo.pose.theta);
  const double turret_err = hal::wrap_angle(goal_.theta - odo.turret_rad);
  if (std::abs(err) <= opt_.heading_tolerance_rad && std::abs(turret_err) <= opt_.heading_tolerance_rad) {
    mode_ = MotionMode::kIdle;
    *outcome = MotionOutcome::kReached;
    return v;
  }
  v.steering_radps = limit(opt_.steering_gain * err, base_.max_steering_radps);
  v.turret_radps = limit(opt_.turret_gain * turret_err, base_.max_turret_radps);
  return v;
}

Velocities GoToPose::drive(const OdometryState& odo, const hal::Vec2& to_goal) const {
  // Steer at the goal, translate when roughly facing it.
  Velocities v;
  const double dist = to_goal.norm();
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
  if (bumped(odo, bumpers, outcome)) return v;  // out of bumps: blocked
  if (mode_ == MotionMode::kBackingOff && back_off(odo, bumpers, &v)) return v;

  const hal::Vec2 to_goal = goal_.translation() - odo.pose.translation();
  if (mode_ == MotionMode::kDriving && to_goal.norm() <= opt_.arrive_tolerance_m) {
    mode_ = use_heading_ ? MotionMode::kFinalTurn : MotionMode::kIdle;
    if (!use_heading_) {
      *outcome = MotionOutcome::kReached;
      return v;
    }
  }
  if (mode_ == MotionMode::kFinalTurn) return final_turn(odo, outcome);
  return drive(odo, to_goal);
}

}  // namespace magellan::controller::motion

namespace magellan::controller::motion {

std::uint64_t GoToPose::state_hash() const {
  hal::Fnv1a h;
  h.add(mode_);
  h.add(goal_);
  h.add(use_heading_);
  h.add(started_us_);
  h.add(bumps_);
  h.add(backoff_from_);
  h.add(escape_rad_);
  h.add(backoff_started_us_);
  return h.value();
}

}  // namespace magellan::controller::motion
