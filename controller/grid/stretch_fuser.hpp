// A grid built while the robot travels: a laser fixed to the base cannot sweep a turret round
// a place (paper 3.1), but it sees the place over a stretch of its way. The laser scans of the
// stretch are fused into one grid, either in a fixed frame (a room grid: the room frame) or
// centred on the robot at the stretch's centre scan, axes along its heading (a place or
// recognition grid, like a sweep grid centred where the robot stood). Scans before the centre
// are held, in memory reserved at construction, until the pose they are fused around is known.
#pragma once

#include <cstdint>

#include "controller/base/fixed_vector.hpp"
#include "controller/grid/evidence_grid.hpp"
#include "controller/grid/sensor_fuser.hpp"
#include "hal/frames.hpp"
#include "hal/geometry.hpp"

namespace magellan::controller::grid {

class StretchFuser {
 public:
  // Holds up to `capacity` scans before a stretch's centre.
  explicit StretchFuser(int capacity);

  // A stretch of `scans` scans centred on scan `centre` (0-based); false (nothing started)
  // when scans < 1, centre is not one of them, or more than the capacity would be held.
  bool start_centred(int scans, int centre);
  // A stretch of `scans` scans fused in `frame` (odometry frame); false when scans < 1.
  bool start_in_frame(int scans, const hal::Pose2& frame);
  void cancel() { active_ = false, held_.clear(); }

  // One period with the robot at `pose` (odometry) and the turret at turret_rad: a frame
  // carrying a laser scan is one scan of the stretch (all its fresh readings are fused, through
  // `fuser`, into `grid`, or held until the centre). True when the last scan is in.
  // Allocates nothing.
  bool step(const hal::SensorFrame& frame, const hal::Pose2& pose, double turret_rad,
            const SensorFuser& fuser, EvidenceGrid& grid);

  bool active() const { return active_; }
  int taken() const { return taken_; }
  int total() const { return scans_; }
  // The grid's frame (odometry): the robot at the centre scan once it is in, or the fixed frame.
  const hal::Pose2& frame() const { return frame_; }
  std::uint64_t state_hash() const;

 private:
  struct Held {
    hal::SensorFrame frame;
    hal::Pose2 pose;
    double turret_rad = 0.0;
  };
  void fuse(const hal::SensorFrame& f, const hal::Pose2& pose, double turret_rad,
            const SensorFuser& fuser, EvidenceGrid& grid) const;

  base::FixedVector<Held> held_;
  bool active_ = false;
  bool framed_ = false;  // frame_ is known (fixed, or the centre scan is in)
  int scans_ = 0;
  int centre_ = 0;
  int taken_ = 0;
  hal::Pose2 frame_;
};

}  // namespace magellan::controller::grid
