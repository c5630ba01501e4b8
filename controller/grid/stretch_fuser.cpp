// Grids fused over a stretch of travel.
#include "controller/grid/stretch_fuser.hpp"

#include "hal/rng.hpp"

namespace magellan::controller::grid {

StretchFuser::StretchFuser(int capacity) : held_(static_cast<std::size_t>(capacity < 0 ? 0 : capacity)) {}

bool StretchFuser::start_centred(int scans, int centre) {
  if (scans < 1 || centre < 0 || centre >= scans || static_cast<std::size_t>(centre) > held_.capacity())
    return false;
  held_.clear();
  active_ = true;
  framed_ = false;
  scans_ = scans;
  centre_ = centre;
  taken_ = 0;
  frame_ = {};
  return true;
}

bool StretchFuser::start_in_frame(int scans, const hal::Pose2& frame) {
  if (scans < 1) return false;
  held_.clear();
  active_ = true;
  framed_ = true;
  scans_ = scans;
  centre_ = 0;
  taken_ = 0;
  frame_ = frame;
  return true;
}

void StretchFuser::fuse(const hal::SensorFrame& f, const hal::Pose2& pose, double turret_rad,
                        const SensorFuser& fuser, EvidenceGrid& grid) const {
  const hal::Vec2 p = frame_.inverse().apply(pose.translation());
  fuser.fuse(grid, {p.x, p.y, hal::wrap_angle(turret_rad - frame_.theta)}, f);
}

bool StretchFuser::step(const hal::SensorFrame& frame, const hal::Pose2& pose, double turret_rad,
                        const SensorFuser& fuser, EvidenceGrid& grid) {
  if (!active_ || frame.laser_count == 0) return false;
  if (!framed_ && taken_ < centre_) {
    held_.push_back({frame, pose, turret_rad});  // the capacity was checked at the start
  } else {
    if (!framed_) {
      // The centre scan: the grid's frame is the robot here; the held scans go in first.
      frame_ = pose;
      framed_ = true;
      for (const Held& h : held_) fuse(h.frame, h.pose, h.turret_rad, fuser, grid);
      held_.clear();
    }
    fuse(frame, pose, turret_rad, fuser, grid);
  }
  if (++taken_ < scans_) return false;
  active_ = false;
  return true;
}

std::uint64_t StretchFuser::state_hash() const {
  hal::Fnv1a h;
  h.add(active_);
  h.add(framed_);
  h.add(scans_);
  h.add(centre_);
  h.add(taken_);
  h.add(frame_);
  h.add(held_.size());
  for (const Held& x : held_) {
    h.add(x.pose);
    h.add(x.turret_rad);
    h.add(x.frame.timestamp_us);
    h.add(x.frame.sonar_fresh);
    h.add(x.frame.ir_fresh);
    h.add(x.frame.sonar_range_m);
    h.add(x.frame.ir_range_m);
    h.add(x.frame.laser_turret_rad);
    h.add(x.frame.encoder_turret_rad);
    h.add(x.frame.laser_count);
    h.add_bytes(x.frame.laser_range_m.data(), sizeof(float) * x.frame.laser_count);
  }
  return h.value();
}

}  // namespace magellan::controller::grid
