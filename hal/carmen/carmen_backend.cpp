// Playing a CARMEN log as a robot.
#include "hal/carmen/carmen_backend.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace magellan::hal::carmen {

void check(const CarmenBackendOptions& o) {
  check(o.noise);
  if (!(o.pace_mps > 0.0 && o.pace_mps < 100.0) || !(o.pace_radps > 0.0 && o.pace_radps < 100.0))
    throw std::invalid_argument("backend pace_mps and pace_radps must be in (0, 100)");
}

bool timestamps_usable(const CarmenLog& log) {
  for (std::size_t i = 1; i < log.scans.size(); ++i)
    if (!(log.scans[i].timestamp_s > log.scans[i - 1].timestamp_s)) return false;
  return true;
}

std::vector<std::uint64_t> scan_schedule(const CarmenLog& log, std::uint64_t period_us,
                                         const CarmenBackendOptions& o) {
  const bool stamped = timestamps_usable(log);
  const double period_s = static_cast<double>(period_us) * 1e-6;
  std::vector<std::uint64_t> t(log.scans.size(), 0);
  for (std::size_t i = 1; i < log.scans.size(); ++i) {
    const LaserScan& a = log.scans[i - 1];
    const LaserScan& b = log.scans[i];
    double dt = b.timestamp_s - a.timestamp_s;
    if (!stamped) {
      const double moved = std::hypot(b.robot.x - a.robot.x, b.robot.y - a.robot.y);
      const double turned = std::abs(wrap_angle(b.robot.theta - a.robot.theta));
      dt = std::max(moved / o.pace_mps, turned / o.pace_radps);
    }
    const double periods = std::round(dt / period_s);
    t[i] = t[i - 1] + static_cast<std::uint64_t>(std::max(1.0, periods));
  }
  return t;
}

CarmenBackend::CarmenBackend(const CarmenLog& log, const RobotConfig& robot,
                             const CarmenBackendOptions& options, std::size_t first_scan,
                             std::uint64_t start_us)
    : log_(log),
      robot_(robot),
      options_(options),
      schedule_(scan_schedule(log, robot.period_us, options)),
      rng_(options.seed),
      now_us_(start_us) {
  check(options);
  first_scan = std::min(first_scan, log.scans.size() - 1);
  start_ = schedule_[first_scan];
  next_ = first_scan;
  segment_ = first_scan;
  truth_ = log.scans[first_scan].robot;
  sense();
}

Pose2 CarmenBackend::truth_at(std::uint64_t period) const {
  const std::vector<LaserScan>& s = log_.scans;
  if (segment_ + 1 >= s.size()) return s.back().robot;
  const Pose2& a = s[segment_].robot;
  const Pose2& b = s[segment_ + 1].robot;
  const double span = static_cast<double>(schedule_[segment_ + 1] - schedule_[segment_]);
  const double f = static_cast<double>(period - schedule_[segment_]) / span;
  return {a.x + f * (b.x - a.x), a.y + f * (b.y - a.y), wrap_angle(a.theta + f * wrap_angle(b.theta - a.theta))};
}

void CarmenBackend::advance() {
  // Encoder redefinitions take effect at the start of the period (the Nomad's dp and da).
  if (command_.define_position) encoder_.x = command_.define_x_m, encoder_.y = command_.define_y_m;
  if (command_.define_angle) {
    encoder_.theta = wrap_angle(command_.define_steering_rad);
    turret_offset_ = wrap_angle(command_.define_turret_rad - command_.define_steering_rad);
  }
  command_ = CommandFrame{};
  ++period_;
  now_us_ += robot_.period_us;
  const std::uint64_t at = start_ + period_;
  while (segment_ + 1 < log_.scans.size() && schedule_[segment_ + 1] <= at) ++segment_;
  const Pose2 before = truth_;
  truth_ = truth_at(at);
  const Pose2 step = before.inverse() * truth_;
  distance_m_ += std::hypot(step.x, step.y);
  encoder_ = encoder_ * noisy_increment(options_.noise, step, rng_);
  sense();
}

void CarmenBackend::sense() {
  SensorFrame& f = frame_;
  f.timestamp_us = now_us_;
  f.sequence = sequence_++;
  f.sonar_fresh = 0;
  f.ir_fresh = 0;
  f.encoder_x_m = encoder_.x;
  f.encoder_y_m = encoder_.y;
  f.encoder_steering_rad = wrap_angle_positive(encoder_.theta);
  f.encoder_turret_rad = wrap_angle_positive(encoder_.theta + turret_offset_);
  f.bumpers = 0;
  f.laser_count = 0;
  scan_ = -1;
  if (next_ < log_.scans.size() && schedule_[next_] <= start_ + period_) {
    const LaserScan& s = log_.scans[next_];
    const LaserGeometry& g = log_.laser;
    for (int k = 0; k < g.rays; ++k) f.laser_range_m[static_cast<std::size_t>(k)] = s.ranges[static_cast<std::size_t>(k * g.stride)];
    f.laser_count = static_cast<std::uint16_t>(g.rays);
    f.laser_turret_rad = f.encoder_turret_rad;
    scan_ = static_cast<int>(next_++);
  }
}

}  // namespace magellan::hal::carmen
