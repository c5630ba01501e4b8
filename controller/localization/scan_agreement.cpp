#include "controller/localization/scan_agreement.hpp"

#include <algorithm>
#include <cmath>

#include "hal/rng.hpp"

namespace magellan::controller::localization {

void check(const ScanAgreementOptions& o, const base::OptionCheck& c) {
  c.range("min_range_m", o.min_range_m, 0.0, 50.0);
  c.require(o.max_range_m > o.min_range_m && o.max_range_m <= 100.0, "max_range_m",
            "must be above min_range_m and at most 100");
  c.range("hit_cells", o.hit_cells, 0, 8);
  c.range("through_margin_m", o.through_margin_m, 0.0, 10.0);
  c.range("miss_weight", o.miss_weight, 0.0, 1.0);
  c.range("window_s", o.window_s, 0.1, 600.0);
  c.range("min_rays", o.min_rays, 1.0, 1e6);
  c.require(o.lost_fraction > 0.0 && o.lost_fraction < 1.0, "lost_fraction", "must be in (0, 1)");
}

ScanAgreement::ScanAgreement(const ScanAgreementOptions& options, const hal::RobotConfig& robot)
    : opt_(base::validate(options, "localization option scan_agreement")), robot_(robot) {}

void ScanAgreement::reset() {
  agree_ = through_ = miss_ = 0.0;
  started_ = false;
}

void ScanAgreement::decay(std::uint64_t now_us) {
  if (started_ && now_us > last_us_) {
    const double k = std::exp(-static_cast<double>(now_us - last_us_) * 1e-6 / opt_.window_s);
    agree_ *= k, through_ *= k, miss_ *= k;
  }
  started_ = true;
  last_us_ = now_us;
}

bool ScanAgreement::occupied_near(const grid::EvidenceGrid& room, hal::Vec2 p, int cells) const {
  const auto c = room.world_to_cell(p);
  if (!c) return false;
  for (int dy = -cells; dy <= cells; ++dy)
    for (int dx = -cells; dx <= cells; ++dx)
      if (room.contains(c->x + dx, c->y + dy) && room.state(c->x + dx, c->y + dy) == grid::CellState::kOccupied)
        return true;
  return false;
}

ScanAgreement::Verdict ScanAgreement::judge(const grid::EvidenceGrid& room, hal::Vec2 origin, double bearing,
                                            double range) const {
  const hal::Vec2 u{std::cos(bearing), std::sin(bearing)};
  const bool echo = range < robot_.laser.max_range_m - 1e-3;
  // Along the ray, half a cell at a time, up to through_margin_m before its end.
  const double step = 0.5 * room.resolution();
  const double until = std::min(echo ? range : robot_.laser.max_range_m, opt_.max_range_m) - opt_.through_margin_m;
  for (double s = opt_.min_range_m; s < until; s += step) {
    const auto c = room.world_to_cell({origin.x + s * u.x, origin.y + s * u.y});
    if (!c) break;
    if (room.state(c->x, c->y) == grid::CellState::kOccupied) return Verdict::kThrough;
  }
  if (!echo || range > opt_.max_range_m) return Verdict::kNone;
  const hal::Vec2 end{origin.x + range * u.x, origin.y + range * u.y};
  if (occupied_near(room, end, opt_.hit_cells)) return Verdict::kAgree;
  const auto c = room.world_to_cell(end);
  return c && room.state(c->x, c->y) == grid::CellState::kFree ? Verdict::kMiss : Verdict::kNone;
}

void ScanAgreement::add(const hal::SensorFrame& f, const hal::Pose2& pose, const grid::EvidenceGrid& room) {
  if (!opt_.enabled || f.laser_count == 0) return;
  decay(f.timestamp_us);
  // The scan's turret heading is in the encoder frame, as the pose is (ObstacleMemory::add).
  const double heading = f.laser_turret_rad;
  const hal::Vec2 o{pose.x + robot_.laser.mount_offset_m * std::cos(heading),
                    pose.y + robot_.laser.mount_offset_m * std::sin(heading)};
  const int rays = std::min<int>(f.laser_count, hal::kMaxLaserRays);
  for (int k = 0; k < rays; ++k) {
    const double r = f.laser_range_m[static_cast<std::size_t>(k)];
    if (r < opt_.min_range_m || r < robot_.laser.min_range_m) continue;
    switch (judge(room, o, heading + robot_.laser_angle(k), r)) {
      case Verdict::kAgree: agree_ += 1.0; break;
      case Verdict::kThrough: through_ += 1.0; break;
      case Verdict::kMiss: miss_ += 1.0; break;
      case Verdict::kNone: break;
    }
  }
}

double ScanAgreement::disagreement() const {
  const double n = judged();
  return n > 0.0 ? (through_ + opt_.miss_weight * miss_) / n : 0.0;
}

bool ScanAgreement::lost() const {
  return opt_.enabled && judged() >= opt_.min_rays && disagreement() > opt_.lost_fraction;
}

std::uint64_t ScanAgreement::state_hash() const {
  hal::Fnv1a h;
  h.add(agree_);
  h.add(through_);
  h.add(miss_);
  h.add(static_cast<double>(last_us_));
  return h.value();
}

}  // namespace magellan::controller::localization
