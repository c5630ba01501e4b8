#include "controller/navigation/obstacle_memory.hpp"

#include <algorithm>
#include <cmath>

#include "hal/rng.hpp"
#include "hal/word_hash.hpp"

namespace magellan::controller::navigation {

void check(const ObstacleMemoryOptions& o, const base::OptionCheck& c) {
  c.range("capacity", o.capacity, 16, 65536);
  c.range("keep_s", o.keep_s, 0.1, 60.0);
  c.range("sonar_range_m", o.sonar_range_m, 0.2, 10.0);
  c.range("laser_range_m", o.laser_range_m, 0.2, 20.0);
}

ObstacleMemory::ObstacleMemory(const ObstacleMemoryOptions& options, const hal::RobotConfig& robot)
    : opt_(base::validate(options, "navigation option obstacles")),
      robot_(robot),
      points_(static_cast<std::size_t>(options.capacity)) {}

void ObstacleMemory::push(const ObstaclePoint& p) {
  if (!points_.full()) {
    points_.push_back(p);
    return;
  }
  points_[next_] = p;
  next_ = (next_ + 1) % points_.size();
}

void ObstacleMemory::add(const hal::SensorFrame& f, const hal::Pose2& pose, double turret_rad) {
  const hal::Vec2 c = pose.translation();
  auto at = [&](double bearing, double mount, double range) {
    return hal::Vec2{c.x + (mount + range) * std::cos(bearing), c.y + (mount + range) * std::sin(bearing)};
  };
  for (int i = 0; i < robot_.sonar.count && i < hal::kSonarCount; ++i) {
    if ((f.sonar_fresh & (1u << i)) == 0 || (mask_ != nullptr && mask_->sonar_out(i))) continue;
    const double r = f.sonar_range_m[static_cast<std::size_t>(i)];
    if (r >= robot_.sonar.max_range_m - 1e-3 || r > opt_.sonar_range_m) continue;  // no echo: no news
    push({at(turret_rad + robot_.sonar_angle(i), robot_.sonar.mount_radius_m, r), f.timestamp_us, PointSource::kSonar});
  }
  for (int i = 0; i < robot_.ir.count && i < hal::kIrCount; ++i) {
    if ((f.ir_fresh & (1u << i)) == 0 || (mask_ != nullptr && mask_->ir_out(i))) continue;
    const double r = f.ir_range_m[static_cast<std::size_t>(i)];
    if (r >= robot_.ir.max_range_m - 1e-3) continue;
    push({at(turret_rad + robot_.ir_angle(i), robot_.ir.mount_radius_m, r), f.timestamp_us, PointSource::kIr});
  }
  if (!opt_.use_laser || f.laser_count == 0) return;
  // The scan's turret heading is in the encoder frame, as the pose is.
  const double base_heading = f.laser_turret_rad;
  const hal::Vec2 o{c.x + robot_.laser.mount_offset_m * std::cos(base_heading),
                    c.y + robot_.laser.mount_offset_m * std::sin(base_heading)};
  for (int k = 0; k < f.laser_count; k += 2) {
    if (mask_ != nullptr && mask_->laser.test(static_cast<std::size_t>(k))) continue;
    const double r = f.laser_range_m[static_cast<std::size_t>(k)];
    if (r >= robot_.laser.max_range_m - 1e-3 || r < robot_.laser.min_range_m || r > opt_.laser_range_m) continue;
    const double b = base_heading + robot_.laser_angle(k);
    push({{o.x + r * std::cos(b), o.y + r * std::sin(b)}, f.timestamp_us, PointSource::kLaser});
  }
}

void ObstacleMemory::transform(const hal::Pose2& t) {
  for (ObstaclePoint& p : points_) p.p = t.apply(p.p);
}

void ObstacleMemory::expire(std::uint64_t now_us) {
  const auto keep = static_cast<std::uint64_t>(opt_.keep_s * 1e6);
  // Oldest first from slot 0, then kept points compacted in order.
  if (next_ != 0) std::rotate(points_.begin(), points_.begin() + static_cast<std::ptrdiff_t>(next_), points_.end());
  next_ = 0;
  std::size_t w = 0;
  for (std::size_t i = 0; i < points_.size(); ++i)
    if (now_us - points_[i].t_us <= keep) points_[w++] = points_[i];
  points_.resize(w);
}

double ObstacleMemory::nearest(hal::Vec2 q) const {
  double best = 1e9;
  for (const ObstaclePoint& p : points_) best = std::min(best, (p.p - q).norm());
  return best;
}

bool on_room_map(const grid::EvidenceGrid* room, hal::Vec2 p) {
  if (room == nullptr) return true;
  const auto cell = room->world_to_cell(p);
  if (!cell) return true;
  for (int dy = -1; dy <= 1; ++dy)
    for (int dx = -1; dx <= 1; ++dx)
      if (room->contains(cell->x + dx, cell->y + dy) && room->state(cell->x + dx, cell->y + dy) != grid::CellState::kFree)
        return true;
  return false;
}

std::uint64_t ObstacleMemory::state_hash() const {
  hal::Fnv1a h;
  hal::WordHash w;
  for (const ObstaclePoint& p : points_) w.add(p.p.x), w.add(p.p.y), w.add(p.t_us), w.add(p.source);
  h.add(w.value());
  h.add(next_);
  return h.value();
}

}  // namespace magellan::controller::navigation
