#include "controller/core/sweep.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace magellan::controller::core {

void SweepOptions::validate() const {
  auto bad = [](const char* what) { throw std::invalid_argument(std::string("sweep option ") + what); };
  if (sonar_sets < 0 || sonar_sets > 64) bad("sonar_sets must be in [0, 64]");
  if (laser_sets < 0 || laser_sets > 720) bad("laser_sets must be in [0, 720]");
  if (sonar_sets + laser_sets == 0) bad("sonar_sets + laser_sets must be positive");
  if (!(sonar_step_rad >= 0 && sonar_step_rad < 1.0)) bad("sonar_step_rad must be in [0, 1)");
  if (!(laser_step_rad >= 0 && laser_step_rad <= 6.3)) bad("laser_step_rad must be in [0, 6.3]");
  if (!(settle_tolerance_rad > 0 && settle_tolerance_rad < 0.1)) bad("settle_tolerance_rad must be in (0, 0.1)");
  if (!(turret_gain > 0)) bad("turret_gain must be positive");
  if (settle_ticks < 0 || settle_ticks > 100) bad("settle_ticks must be in [0, 100]");
  if (max_ticks < 1) bad("max_ticks must be positive");
}

Sweep::Sweep(const SweepOptions& options, const hal::BaseConfig& base) : opt_(options), base_(base) {
  opt_.validate();
}

void Sweep::start(const OdometryState& odo) {
  active_ = true;
  start_turret_ = odo.turret_rad;
  set_ = 0;
  still_ = 0;
  sets_taken_ = 0;
  ticks_ = 0;
  returning_ = false;
}

double Sweep::target() const {
  if (returning_) return start_turret_;
  if (set_ < opt_.sonar_sets) return start_turret_ + set_ * opt_.sonar_step_rad;
  return start_turret_ + (set_ - opt_.sonar_sets) * opt_.laser_step_rad;
}

SweepAction Sweep::step(const OdometryState& odo, Velocities* out) {
  *out = Velocities{};
  if (!active_) return SweepAction::kDone;
  if (++ticks_ > opt_.max_ticks) {
    active_ = false;
    return SweepAction::kFailed;
  }
  const double err = hal::wrap_angle(target() - odo.turret_rad);
  if (std::abs(err) > opt_.settle_tolerance_rad) {
    still_ = 0;
    // Proportional approach, never faster than the turret may go, and slow enough to stop
    // inside one period at the target.
    const double rate = std::clamp(opt_.turret_gain * err, -base_.max_turret_radps, base_.max_turret_radps);
    out->turret_radps = rate;
    return SweepAction::kMoving;
  }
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

}  // namespace magellan::controller::core
