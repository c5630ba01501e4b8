#include "controller/core/frame_guard.hpp"

#include <cmath>

#include "hal/rng.hpp"

namespace magellan::controller::core {

namespace {
std::uint64_t micros(double s) { return static_cast<std::uint64_t>(std::llround(s * 1e6)); }
// A coordinate beyond any building (km): the encoders are broken, not far away.
constexpr double kMaxEncoder_m = 1e6;
bool finite_encoders(const hal::SensorFrame& f) {
  for (double v : {f.encoder_x_m, f.encoder_y_m})
    if (!std::isfinite(v) || std::abs(v) > kMaxEncoder_m) return false;
  return std::isfinite(f.encoder_steering_rad) && std::isfinite(f.encoder_turret_rad);
}
}  // namespace

void check(const FrameGuardOptions& o, const base::OptionCheck& c) {
  c.range("stale_after_s", o.stale_after_s, 0.0, 3600.0);
  c.range("max_lag_s", o.max_lag_s, 0.0, 3600.0);
  c.range("gap_after_s", o.gap_after_s, 0.0, 3600.0);
  c.range("range_limit_factor", o.range_limit_factor, 1.0, 1000.0);
}

FrameGuard::FrameGuard(const FrameGuardOptions& options, const hal::RobotConfig& robot)
    : options_(base::validate(options, "frame guard option")),
      robot_(robot),
      period_us_(robot.period_us),
      stale_after_us_(micros(options.stale_after_s)) {}

bool FrameGuard::bad(double range_m, double max_range_m) const {
  return !std::isfinite(range_m) || range_m < 0.0 || range_m > options_.range_limit_factor * max_range_m;
}

void FrameGuard::drop_bad_readings(hal::SensorFrame* f) {
  dropped_ = {};
  for (int i = 0; i < hal::kSonarCount; ++i)
    if (((f->sonar_fresh >> i) & 1u) && bad(f->sonar_range_m[i], robot_.sonar.max_range_m)) {
      f->sonar_fresh = static_cast<std::uint16_t>(f->sonar_fresh & ~(1u << i));
      ++dropped_.sonar;
    }
  for (int i = 0; i < hal::kIrCount; ++i)
    if (((f->ir_fresh >> i) & 1u) && bad(f->ir_range_m[i], robot_.ir.max_range_m)) {
      f->ir_fresh = static_cast<std::uint16_t>(f->ir_fresh & ~(1u << i));
      ++dropped_.ir;
    }
  if (f->laser_count == 0) return;
  bool scan_bad = f->laser_count > hal::kMaxLaserRays || !std::isfinite(f->laser_turret_rad);
  for (int k = 0; k < f->laser_count && k < hal::kMaxLaserRays && !scan_bad; ++k)
    scan_bad = bad(f->laser_range_m[static_cast<std::size_t>(k)], robot_.laser.max_range_m);
  if (scan_bad) {
    f->laser_count = 0;
    dropped_.laser_scan = true;
  }
}

FrameVerdict FrameGuard::check(const hal::SensorFrame& in, hal::SensorFrame* clean) {
  ++ticks_since_;
  gap_us_ = 0;
  if (!finite_encoders(in)) return FrameVerdict::kNotFinite;
  if (started_) {
    if (in.timestamp_us <= last_us_) return FrameVerdict::kNotAdvancing;
    const std::uint64_t expected = last_us_ + ticks_since_ * period_us_;
    const std::uint64_t lag = expected > in.timestamp_us ? expected - in.timestamp_us : 0;
    if (lag > micros(options_.max_lag_s)) return FrameVerdict::kLate;
    const std::uint64_t ahead = in.timestamp_us > expected ? in.timestamp_us - expected : 0;
    if (ahead > micros(options_.gap_after_s)) gap_us_ = ahead;
  }
  started_ = true;
  last_us_ = in.timestamp_us;
  ticks_since_ = 0;
  *clean = in;
  drop_bad_readings(clean);
  return FrameVerdict::kUse;
}

std::uint64_t FrameGuard::state_hash() const {
  hal::Fnv1a h;
  h.add(started_);
  h.add(last_us_);
  h.add(ticks_since_);
  return h.value();
}

}  // namespace magellan::controller::core
