// What the reactive behaviours avoid: obstacle points from the sonar ring, the IR ring and the
// laser, in the odometry (room) frame, kept for a few seconds in a fixed ring.
//
// The sonar's 25 deg cone does not say where in the cone the echo came from, and a wall met
// at a glancing angle mirrors the pulse away (a reading at max range, or a long one over a
// reflected path). So a sonar echo is a point on the cone's axis, kept only within
// sonar_range_m; a miss clears nothing. Memory fills the gaps: the turret turns while
// driving, and a wall one sonar misses another sees moments later. IR and laser points are
// precise and fill in the short range where the sonar is blind (under 6 in).
#pragma once

#include <cstdint>

#include "controller/base/fixed_vector.hpp"
#include "controller/base/option_check.hpp"
#include "controller/grid/evidence_grid.hpp"
#include "controller/grid/sensor_mask.hpp"
#include "hal/frames.hpp"
#include "hal/geometry.hpp"
#include "hal/robot_config.hpp"

namespace magellan::controller::navigation {

struct ObstacleMemoryOptions {
  int capacity = 512;            // points held (the oldest is overwritten)
  double keep_s = 2.5;           // a point is forgotten after this long: people move
  double sonar_range_m = 2.5;    // sonar echoes beyond this are not obstacles to steer by
  double laser_range_m = 3.0;    // nor laser points
  bool use_laser = true;
};

void check(const ObstacleMemoryOptions& o, const base::OptionCheck& c);

enum class PointSource : std::uint8_t { kSonar, kIr, kLaser };

struct ObstaclePoint {
  hal::Vec2 p;
  std::uint64_t t_us = 0;
  PointSource source = PointSource::kSonar;
};

// Whether point p (in the room's frame) is on the room's map: an occupied or unknown cell at
// it or next to it (the pose is good to a cell or so), or beyond the grid, where there is
// nothing to compare with; false: something the map does not have -- a person, moved
// furniture. Null room: every point is.
bool on_room_map(const grid::EvidenceGrid* room, hal::Vec2 p);

class ObstacleMemory {
 public:
  ObstacleMemory(const ObstacleMemoryOptions& options, const hal::RobotConfig& robot);

  // Adds the fresh readings of a frame taken at the odometry pose / turret angle given.
  void add(const hal::SensorFrame& f, const hal::Pose2& pose, double turret_rad);
  // Adds one point (what add() does per reading; tests place obstacles with it).
  void add_point(const ObstaclePoint& p) { push(p); }
  // Leaves out the readings `mask` marks (sensors judged faulty) from every later add();
  // null: none. The mask is read, not copied: it must outlive the memory's use of it.
  void exclude(const grid::SensorMask* mask) { mask_ = mask; }
  // Moves every point by t (an encoder redefinition: pose' = t * pose).
  void transform(const hal::Pose2& t);
  void clear() { points_.clear(), next_ = 0; }
  // Drops points older than keep_s.
  void expire(std::uint64_t now_us);

  int size() const { return static_cast<int>(points_.size()); }
  const ObstaclePoint& operator[](int i) const { return points_[static_cast<std::size_t>(i)]; }
  // Distance from q to the nearest point (a large value when none).
  double nearest(hal::Vec2 q) const;
  std::uint64_t state_hash() const;

 private:
  void push(const ObstaclePoint& p);

  ObstacleMemoryOptions opt_;
  hal::RobotConfig robot_;
  const grid::SensorMask* mask_ = nullptr;
  base::FixedVector<ObstaclePoint> points_;
  std::size_t next_ = 0;  // slot the next point overwrites once full
};

}  // namespace magellan::controller::navigation
