#include "controller/motion/sweep.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "hal/rng.hpp"

namespace magellan::controller::motion {

void check(const SweepOptions& o, const base::OptionCheck& c) {
  c.range("sonar_sets", o.sonar_sets, 0, 64);
  c.range("laser_sets", o.laser_sets, 0, 720);
  c.require(o.sonar_sets + o.laser_sets > 0, "sonar_sets", "sonar_sets + laser_sets must be positive");
  c.require(o.sonar_step_rad >= 0 && o.sonar_step_rad < 1.0, "sonar_step_rad", "must be in [0, 1)");
  c.range("laser_step_rad", o.laser_step_rad, 0.0, 6.3);
  c.require(o.settle_tolerance_rad > 0 && o.settle_tolerance_rad < 0.1, "settle_tolerance_rad", "must be in (0, 0.1)");
  c.require(o.turret_gain > 0 && std::isfinite(o.turret_gain), "turret_gain", "must be positive");
  c.range("settle_ticks", o.settle_ticks, 0, 100);
  c.range("max_ticks", o.max_ticks, 1, 1 << 24);
  c.range("stall_ticks", o.stall_ticks, 1, 1 << 24);
  c.range("stall_rate_radps", o.stall_rate_radps, 1e-4, 10.0);
  c.range("stall_motion_rad", o.stall_motion_rad, 0.0, 0.1);
  c.nested("still", o.still);
}

Sweep::Sweep(const SweepOptions& options, const hal::BaseConfig& base)
    : opt_(base::validate(options, "sweep option")), base_(base) {}

void Sweep::start(const OdometryState& odo) {
  active_ = true;
  start_turret_ = odo.turret_rad;
  set_ = 0;
  still_ = 0;
  sets_taken_ = 0;
  ticks_ = 0;
  returning_ = false;
  commanded_radps_ = 0.0;
  last_turret_ = odo.turret_rad;
  unmoved_ = 0;
  stalled_ = false;
}

bool Sweep::stall(const OdometryState& odo) {
  const double moved = std::abs(hal::wrap_angle(odo.turret_rad - last_turret_));
  const bool asked = std::abs(commanded_radps_) >= opt_.stall_rate_radps;
  unmoved_ = asked && moved < opt_.stall_motion_rad ? unmoved_ + 1 : 0;
  last_turret_ = odo.turret_rad;
  return unmoved_ >= opt_.stall_ticks;
}

double Sweep::target() const {
  if (returning_) return start_turret_;
  if (set_ < opt_.sonar_sets) return start_turret_ + set_ * opt_.sonar_step_rad;
  return start_turret_ + (set_ - opt_.sonar_sets) * opt_.laser_step_rad;
}

SweepAction Sweep::step(const OdometryState& odo, Velocities* out) {
  *out = Velocities{};
  if (!active_) return SweepAction::kDone;
  if (++ticks_ > opt_.max_ticks || stall(odo)) {
    active_ = false;
    stalled_ = unmoved_ >= opt_.stall_ticks;
    return SweepAction::kFailed;
  }
  const double err = hal::wrap_angle(target() - odo.turret_rad);
  if (std::abs(err) > opt_.settle_tolerance_rad) {
    still_ = 0;
    // Proportional approach, never faster than the turret may go, and slow enough to stop
    // inside one period at the target.
    const double rate = std::clamp(opt_.turret_gain * err, -base_.max_turret_radps, base_.max_turret_radps);
    out->turret_radps = rate;
    commanded_radps_ = rate;
    return SweepAction::kMoving;
  }
  commanded_radps_ = 0.0;
  if (still_ < opt_.settle_ticks) {
    ++still_;
    return SweepAction::kMoving;
  }
  still_ = 0;
  if (returning_) {
    active_ = false;
    return SweepAction::kDone;
  }
  const SweepAction action = set_ < opt_.sonar_sets ? SweepAction::kFuseSonar : SweepAction::kFuseLaser;
  ++set_;
  ++sets_taken_;
  if (set_ >= opt_.sonar_sets + opt_.laser_sets) returning_ = true;
  return action;
}

}  // namespace magellan::controller::motion

namespace magellan::controller::motion {

std::uint64_t Sweep::state_hash() const {
  hal::Fnv1a h;
  h.add(active_);
  h.add(start_turret_);
  h.add(set_);
  h.add(still_);
  h.add(sets_taken_);
  h.add(ticks_);
  h.add(returning_);
  h.add(commanded_radps_);
  h.add(last_turret_);
  h.add(unmoved_);
  h.add(stalled_);
  return h.value();
}

}  // namespace magellan::controller::motion
