#include "hal/sim/fault_injector.hpp"

#include "hal/geometry.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace magellan::hal::sim {

namespace nomad = hal::nomad200;

namespace {
constexpr std::uint64_t kFaultStream = 0xFA017ED5EEDull;  // a stream apart from physics and noise

std::uint64_t micros(double s) { return static_cast<std::uint64_t>(std::llround(s * 1e6)); }

void check_sensor(const Fault& f, int count, const char* what) {
  if (f.sensor >= count)
    throw std::invalid_argument("fault " + std::string(to_string(f.kind)) + ": sensor " + std::to_string(f.sensor) +
                                " does not exist; the robot has " + std::to_string(count) + " " + what +
                                " (0 to " + std::to_string(count - 1) + ")");
}
}  // namespace

FaultInjector::FaultInjector(std::vector<Fault> faults, const hal::RobotConfig& robot, std::uint64_t seed,
                             std::uint64_t armed_us)
    : faults_(std::move(faults)), robot_(robot), rng_(seed ^ kFaultStream), armed_us_(armed_us) {
  for (const Fault& f : faults_) {
    if (f.kind == FaultKind::kSonarDead || f.kind == FaultKind::kSonarStuck || f.kind == FaultKind::kSonarNoisy)
      check_sensor(f, robot.sonar.count, "sonar transducers");
    if (f.kind == FaultKind::kIrStuck) check_sensor(f, robot.ir.count, "IR sensors");
    if (f.kind == FaultKind::kBumperStuck) check_sensor(f, robot.base.bumper_segments, "bumper segments");
  }
}

bool FaultInjector::active(const Fault& f, std::uint64_t now_us) const {
  const std::uint64_t from = armed_us_ + micros(f.start_s);
  return now_us >= from && (f.duration_s <= 0.0 || now_us < from + micros(f.duration_s));
}

bool FaultInjector::any(FaultKind k, std::uint64_t now_us, const Fault** which) const {
  for (const Fault& f : faults_)
    if (f.kind == k && active(f, now_us)) {
      if (which) *which = &f;
      return true;
    }
  return false;
}

bool FaultInjector::turret_stalled(std::uint64_t now_us) const { return any(FaultKind::kTurretStall, now_us); }

double FaultInjector::travel_factor(std::uint64_t now_us) const {
  double factor = 1.0;
  for (const Fault& f : faults_) {
    if (f.kind != FaultKind::kEncoderSlip || !active(f, now_us)) continue;
    const std::uint64_t since = now_us - armed_us_ - micros(f.start_s);
    if (since % micros(f.every_s) < micros(f.burst_s)) factor *= 1.0 - f.slip;
  }
  return factor;
}

void FaultInjector::laser_sector(const Fault& f, nomad::NativeReadings& r) const {
  const std::int32_t blank = nomad::metres_to_in10(robot_.laser.max_range_m);
  for (int k = 0; k < r.laser_count; ++k) {
    const double off = hal::rad_to_deg(robot_.laser_angle(k) - robot_.laser.centre_rad);
    if (off >= f.from_deg - 1e-9 && off <= f.to_deg + 1e-9) r.laser_in10[static_cast<std::size_t>(k)] = blank;
  }
}

void FaultInjector::readings(nomad::NativeReadings& r, std::uint64_t now_us) {
  const hal::SonarConfig& s = robot_.sonar;
  for (const Fault& f : faults_) {
    if (!active(f, now_us)) continue;
    const auto i = static_cast<std::size_t>(f.sensor);
    const bool sonar = (r.sonar_fresh >> f.sensor) & 1u;
    switch (f.kind) {
      case FaultKind::kSonarDead:
        if (sonar) r.sonar_in10[i] = nomad::metres_to_in10(s.max_range_m);
        break;
      case FaultKind::kSonarStuck:
        if (sonar) r.sonar_in10[i] = nomad::metres_to_in10(std::clamp(f.range_m, s.min_range_m, s.max_range_m));
        break;
      case FaultKind::kSonarNoisy:
        if (sonar) {
          const double m = nomad::in10_to_metres(r.sonar_in10[i]) + rng_.normal(0.0, f.sigma_m);
          r.sonar_in10[i] = nomad::metres_to_in10(std::clamp(m, s.min_range_m, s.max_range_m));
        }
        break;
      case FaultKind::kIrStuck:
        if ((r.ir_fresh >> f.sensor) & 1u)
          r.ir_in10[i] = nomad::metres_to_in10(std::clamp(f.range_m, 0.0, robot_.ir.max_range_m));
        break;
      case FaultKind::kLaserDropout:
        if (r.laser_count > 0 && rng_.chance(f.probability)) r.laser_count = 0;
        break;
      case FaultKind::kLaserSector: laser_sector(f, r); break;
      case FaultKind::kBumperStuck: r.bumpers |= 1u << f.sensor; break;
      default: break;  // physics and delivery faults act elsewhere
    }
  }
}

void FaultInjector::garble(hal::SensorFrame& f, std::uint64_t now_us) {
  const Fault* g = nullptr;
  if (!any(FaultKind::kFrameGarbage, now_us, &g) || !rng_.chance(g->probability)) return;
  const double values[] = {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
                           -1.0, 1e9};
  const double v = values[rng_.below(4)];
  const double encoder = values[rng_.below(2)];  // an encoder: not a number, or infinite
  switch (rng_.below(5)) {
    case 0: f.sonar_range_m[rng_.below(hal::kSonarCount)] = static_cast<float>(v); break;
    case 1: f.ir_range_m[rng_.below(hal::kIrCount)] = static_cast<float>(v); break;
    case 2:
      if (f.laser_count > 0) f.laser_range_m[rng_.below(f.laser_count)] = static_cast<float>(v);
      break;
    case 3: f.encoder_x_m = encoder; break;
    default: f.encoder_turret_rad = encoder; break;
  }
}

int FaultInjector::frames_lost(std::uint64_t now_us) {
  const Fault* m = nullptr;
  if (!any(FaultKind::kFrameMissing, now_us, &m) || !rng_.chance(m->probability)) return 0;
  return m->frames;
}

const hal::SensorFrame& FaultInjector::deliver(const hal::SensorFrame& taken, const hal::SensorFrame& last,
                                               std::uint64_t now_us) {
  const Fault* late = nullptr;
  if (!any(FaultKind::kFrameLate, now_us, &late)) {
    late_.clear();
  } else {
    late_.push_back(taken);
    const std::uint64_t due = now_us >= micros(late->delay_s) ? now_us - micros(late->delay_s) : 0;
    while (late_.size() > 1 && late_[1].timestamp_us <= due) late_.pop_front();
    return late_.front().timestamp_us <= due ? late_.front() : last;
  }
  const Fault* repeat = nullptr;
  if (any(FaultKind::kFrameRepeat, now_us, &repeat) && rng_.chance(repeat->probability)) return last;
  return taken;
}

}  // namespace magellan::hal::sim
