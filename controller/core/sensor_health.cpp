#include "controller/core/sensor_health.hpp"

#include <algorithm>
#include <cmath>

#include "hal/rng.hpp"
#include "hal/word_hash.hpp"

namespace magellan::controller::core {

void check(const SensorHealthOptions& o, const base::OptionCheck& c) {
  c.range("stuck_readings", o.stuck_readings, 2, 1 << 20);
  c.range("stuck_tolerance_m", o.stuck_tolerance_m, 0.0, 1.0);
  c.range("stuck_turn_rad", o.stuck_turn_rad, 0.01, 100.0);
  c.range("blank_readings", o.blank_readings, 2, 1 << 20);
  c.range("blank_turn_rad", o.blank_turn_rad, 0.01, 100.0);
  c.range("blank_peer_returns", o.blank_peer_returns, 1, 1 << 20);
  c.range("stuck_bumper_m", o.stuck_bumper_m, 0.01, 100.0);
  c.range("silent_ticks", o.silent_ticks, 1, 1 << 20);
  c.range("stall_ticks", o.stall_ticks, 1, 1 << 24);
  c.range("stall_rate_radps", o.stall_rate_radps, 1e-4, 10.0);
  c.range("stall_motion_rad", o.stall_motion_rad, 0.0, 0.1);
}

SensorHealth::SensorHealth(const SensorHealthOptions& options, const hal::RobotConfig& robot)
    : options_(base::validate(options, "sensor health option")), robot_(robot) {}

void SensorHealth::count_returns(const hal::SensorFrame& f) {
  auto seen = [&](double r) {
    seen_sonar_ += r < robot_.sonar.max_range_m;
    seen_laser_ += r < robot_.laser.max_range_m;
  };
  for (int i = 0; i < std::min(robot_.sonar.count, hal::kSonarCount); ++i)
    if (((f.sonar_fresh >> i) & 1u) && !mask_.sonar_out(i)) seen(f.sonar_range_m[i]);
  for (int k = 0; k < f.laser_count; ++k)
    if (!mask_.laser.test(static_cast<std::size_t>(k))) seen(f.laser_range_m[static_cast<std::size_t>(k)]);
}

int SensorHealth::watch(Channel& c, double range_m, double min_range_m, double max_range_m, bool blank_test,
                        std::uint64_t peers) {
  const double h = heading_;
  if (range_m <= min_range_m + options_.stuck_tolerance_m) {
    // Something at or inside the minimum range (the robot against a wall): many directions
    // read the same then, so it is no sign of a stuck sensor; it is a return, though.
    c.blank = 0;
    c.same = 0;
    c.ref_m = -1.0f;
    if (!c.out) return 0;
    c.out = false;
    return -1;
  }
  if (range_m >= max_range_m) {
    c.same = 0;
    c.ref_m = -1.0f;
    if (c.blank++ == 0) c.blank_lo = c.blank_hi = h, c.peers_at = peers;
    c.blank_lo = std::min(c.blank_lo, h);
    c.blank_hi = std::max(c.blank_hi, h);
    if (c.out || !blank_test || c.blank < options_.blank_readings ||
        c.blank_hi - c.blank_lo < options_.blank_turn_rad || peers - c.peers_at < static_cast<std::uint64_t>(options_.blank_peer_returns))
      return 0;
    c.out = true;
    c.why = SensorFault::kBlank;
    return 1;
  }
  c.blank = 0;
  if (c.same > 0 && std::abs(range_m - c.ref_m) <= options_.stuck_tolerance_m) {
    ++c.same;
  } else {
    c.ref_m = static_cast<float>(range_m);
    c.same = 1;
    c.same_lo = c.same_hi = h;
  }
  c.same_lo = std::min(c.same_lo, h);
  c.same_hi = std::max(c.same_hi, h);
  if (c.out) {  // a return, and a new reading if it was stuck: working again
    if (c.why == SensorFault::kStuck && c.same > 1) return 0;
    c.out = false;
    return -1;
  }
  if (c.same < options_.stuck_readings || c.same_hi - c.same_lo < options_.stuck_turn_rad) return 0;
  c.out = true;
  c.why = SensorFault::kStuck;
  return 1;
}

void SensorHealth::note(Changes& ch, int index, int change, SensorFault why) const {
  if (change > 0) {
    if (ch.first_out < 0) ch.first_out = index, ch.why = why;
    ch.last_out = index;
  } else if (change < 0) {
    if (ch.first_in < 0) ch.first_in = index;
    ch.last_in = index;
  }
}

void SensorHealth::report(SensorKind kind, const Changes& ch, Emit emit, void* owner) const {
  if (ch.first_out >= 0)
    emit(owner, Severity::kWarning,
         SensorExcluded{kind, ch.why, static_cast<std::uint16_t>(ch.first_out),
                        static_cast<std::uint16_t>(ch.last_out - ch.first_out + 1)});
  if (ch.first_in >= 0)
    emit(owner, Severity::kInfo,
         SensorRestored{kind, static_cast<std::uint16_t>(ch.first_in), static_cast<std::uint16_t>(ch.last_in - ch.first_in + 1)});
}

void SensorHealth::watch_bumpers(std::uint32_t bumpers, double distance_m, Emit emit, void* owner) {
  Changes ch;
  const int segments = std::min(robot_.base.bumper_segments, 32);
  for (int k = 0; k < segments; ++k) {
    const std::uint32_t bit = 1u << k;
    if (!(bumpers & bit)) {
      pressed_ &= ~bit;
      if (bumpers_out_ & bit) bumpers_out_ &= ~bit, note(ch, k, -1, SensorFault::kStuck);
      continue;
    }
    if (!(pressed_ & bit)) pressed_ |= bit, pressed_at_m_[static_cast<std::size_t>(k)] = distance_m;
    if (!(bumpers_out_ & bit) && distance_m - pressed_at_m_[static_cast<std::size_t>(k)] >= options_.stuck_bumper_m)
      bumpers_out_ |= bit, note(ch, k, 1, SensorFault::kStuck);
  }
  report(SensorKind::kBumper, ch, emit, owner);
}

void SensorHealth::watch_laser_scans(const hal::SensorFrame& f, Emit emit, void* owner) {
  if (f.laser_count > 0) {
    ticks_without_scan_ = 0;
    if (silent_) {
      silent_ = false;
      emit(owner, Severity::kInfo, SensorRestored{SensorKind::kLaser, 0, 0});
    }
    return;
  }
  // A robot with a laser whose laser gives no scan: from the start, or since the last one.
  if (robot_.laser.rays <= 0 || silent_ || ++ticks_without_scan_ < options_.silent_ticks) return;
  silent_ = true;
  emit(owner, Severity::kWarning, SensorExcluded{SensorKind::kLaser, SensorFault::kSilent, 0, 0});
}

void SensorHealth::watch_turret(double step_rad, double commanded_radps, Emit emit, void* owner) {
  const bool asked = std::abs(commanded_radps) >= options_.stall_rate_radps;
  turret_unmoved_ = asked && std::abs(step_rad) < options_.stall_motion_rad ? turret_unmoved_ + 1 : 0;
  if (!turret_stalled_ && turret_unmoved_ >= options_.stall_ticks) {
    turret_stalled_ = true;
    emit(owner, Severity::kWarning, SensorExcluded{SensorKind::kTurret, SensorFault::kStuck, 0, 1});
  } else if (turret_stalled_ && std::abs(step_rad) >= options_.stall_motion_rad) {
    turret_stalled_ = false;
    emit(owner, Severity::kInfo, SensorRestored{SensorKind::kTurret, 0, 1});
  }
}

void SensorHealth::observe(const hal::SensorFrame& f, double distance_m, double turret_commanded_radps, Emit emit,
                           void* owner) {
  if (!options_.enabled) return;
  // The turret's own turning: a jump faster than it can turn is an encoder definition (a
  // correction, a set pose, a room change), not a turn of the sensors.
  const double step = hal::wrap_angle(f.encoder_turret_rad - turret_prev_);
  const bool turned = started_ && std::abs(step) <= 1.5 * robot_.base.max_turret_radps * robot_.period_s();
  if (turned) heading_ += step;
  if (started_) watch_turret(turned ? step : 0.0, turret_commanded_radps, emit, owner);
  started_ = true;
  turret_prev_ = f.encoder_turret_rad;
  count_returns(f);
  Changes sonar, ir, laser;
  for (int i = 0; i < std::min(robot_.sonar.count, hal::kSonarCount); ++i) {
    if (!((f.sonar_fresh >> i) & 1u)) continue;
    Channel& c = sonar_[static_cast<std::size_t>(i)];
    const int change = watch(c, f.sonar_range_m[i], robot_.sonar.min_range_m, robot_.sonar.max_range_m, true, seen_sonar_);
    note(sonar, i, change, c.why);
    if (change) mask_.sonar = static_cast<std::uint16_t>(c.out ? mask_.sonar | (1u << i) : mask_.sonar & ~(1u << i));
  }
  for (int i = 0; i < std::min(robot_.ir.count, hal::kIrCount); ++i) {
    if (!((f.ir_fresh >> i) & 1u)) continue;
    Channel& c = ir_[static_cast<std::size_t>(i)];
    const int change = watch(c, f.ir_range_m[i], 0.0, robot_.ir.max_range_m, false, 0);
    note(ir, i, change, c.why);
    if (change) mask_.ir = static_cast<std::uint16_t>(c.out ? mask_.ir | (1u << i) : mask_.ir & ~(1u << i));
  }
  const int rays = std::min<int>(f.laser_count, hal::kMaxLaserRays);
  laser_used_ = std::max(laser_used_, rays);
  for (int k = 0; k < rays; ++k) {
    Channel& c = laser_[static_cast<std::size_t>(k)];
    const int change = watch(c, f.laser_range_m[static_cast<std::size_t>(k)], robot_.laser.min_range_m,
                             robot_.laser.max_range_m, true, seen_laser_);
    note(laser, k, change, c.why);
    if (change) mask_.laser.set(static_cast<std::size_t>(k), c.out);
  }
  report(SensorKind::kSonar, sonar, emit, owner);
  report(SensorKind::kIr, ir, emit, owner);
  report(SensorKind::kLaser, laser, emit, owner);
  watch_bumpers(f.bumpers, distance_m, emit, owner);
  watch_laser_scans(f, emit, owner);
}

std::uint64_t SensorHealth::state_hash() const {
  hal::Fnv1a h;
  hal::WordHash w;
  auto add = [&w](const Channel& c) {
    w.add(c.ref_m);
    w.add(c.same);
    w.add(c.same_lo);
    w.add(c.same_hi);
    w.add(c.blank);
    w.add(c.blank_lo);
    w.add(c.blank_hi);
    w.add(c.peers_at);
    w.add(c.out);
    w.add(c.why);
  };
  for (const Channel& c : sonar_) add(c);
  for (const Channel& c : ir_) add(c);
  // Channels no frame has reached are as constructed: hashing them would say nothing.
  for (int k = 0; k < laser_used_; ++k) add(laser_[static_cast<std::size_t>(k)]);
  h.add(w.value());
  h.add(laser_used_);
  h.add(heading_);
  h.add(turret_prev_);
  h.add(seen_sonar_);
  h.add(seen_laser_);
  h.add(pressed_);
  h.add(bumpers_out_);
  for (double d : pressed_at_m_) h.add(d);
  h.add(ticks_without_scan_);
  h.add(silent_);
  h.add(turret_unmoved_);
  h.add(turret_stalled_);
  return h.value();
}

}  // namespace magellan::controller::core
