// Whether the laser still agrees with the active room grid at the odometry pose: a quick,
// bounded test for a robot that is not where it believes (carried away, or a registration
// accepted wrongly), much sooner than rejected registrations tell (one every metre or so).
//
// Each laser ray of a frame (min_range_m .. max_range_m) is judged against the room grid at
// the pose: it *agrees* when its end lies within hit_cells of an occupied cell; it *sees
// through* when it passes an occupied cell more than through_margin_m before its end (a
// person cannot make that, only a wrong pose or a removed obstacle); it *misses* when its end
// lies on known free floor away from any occupied cell (a person, moved furniture, or a wrong
// pose). Rays ending on unknown cells are not judged. The counts decay with window_s, and the
// disagreement is (through + miss_weight * miss) / (agree + through + miss): with
// miss_weight 0.5, people filling the whole view reach only 0.5, below lost_fraction.
#pragma once

#include <cstdint>

#include "controller/base/option_check.hpp"
#include "controller/grid/evidence_grid.hpp"
#include "hal/frames.hpp"
#include "hal/geometry.hpp"
#include "hal/robot_config.hpp"

namespace magellan::controller::localization {

struct ScanAgreementOptions {
  bool enabled = true;
  double min_range_m = 0.5;       // shorter rays: the robot's own surroundings, people
  double max_range_m = 6.0;       // longer rays: a heading error of a degree moves the end a cell
  int hit_cells = 2;              // an end within this many cells of an occupied cell agrees
  double through_margin_m = 0.6;  // an occupied cell this far before the end: seen through
  double miss_weight = 0.5;       // a miss counts half: people are misses too
  double window_s = 6.0;          // the counts' time constant (the turret turns in 4 s)
  double min_rays = 60.0;         // judged rays (decayed) before an answer
  double lost_fraction = 0.6;     // disagreement above this: lost
};

void check(const ScanAgreementOptions& o, const base::OptionCheck& c);

class ScanAgreement {
 public:
  ScanAgreement(const ScanAgreementOptions& options, const hal::RobotConfig& robot);

  // Judges the frame's laser rays at `pose` (odometry, the room grid's frame).
  void add(const hal::SensorFrame& f, const hal::Pose2& pose, const grid::EvidenceGrid& room);
  // Forgets everything (a new pose from recognition, another room).
  void reset();
  double judged() const { return agree_ + through_ + miss_; }
  double disagreement() const;
  bool lost() const;
  const ScanAgreementOptions& options() const { return opt_; }
  std::uint64_t state_hash() const;

 private:
  enum class Verdict : std::uint8_t { kNone, kAgree, kThrough, kMiss };
  Verdict judge(const grid::EvidenceGrid& room, hal::Vec2 origin, double bearing, double range) const;
  bool occupied_near(const grid::EvidenceGrid& room, hal::Vec2 p, int cells) const;
  void decay(std::uint64_t now_us);

  ScanAgreementOptions opt_;
  hal::RobotConfig robot_;
  double agree_ = 0.0, through_ = 0.0, miss_ = 0.0;
  std::uint64_t last_us_ = 0;
  bool started_ = false;
};

}  // namespace magellan::controller::localization
