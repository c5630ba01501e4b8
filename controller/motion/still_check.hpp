// Whether the base stayed where it was during a sweep. A sweep assumes a still base: every set
// is fused from one point. A robot pushed, carried or bumped aside halfway builds a grid of two
// places, and recognition on it names the first with the pose of neither. Odometry cannot tell
// (the wheels did not turn), the ranges can: the turret comes back to the bearings it started
// at -- the sonar ring at every multiple of its spacing (the 10 degree laser steps meet it at
// 0, 90, 180, 270 and 360 degrees), the laser at the start heading -- and from one point the
// same bearings read the same ranges, give or take noise, a specular echo that comes and goes,
// and whoever walks through the beams.
//
// At every set whose heading lines up with the first set's, the check keeps a snapshot of the
// ranges by bearing and compares it with each earlier snapshot: the share of the compared
// beams that agree (both "no echo", or within tolerance_m plus tolerance_fraction of the
// longer range; a beam at its minimum range -- someone against the robot -- tells nothing).
// The upper median of those shares decides: below min_agreement the base moved. A person, or
// an echo that changed, spoils one snapshot's agreement with some of the others, not with
// most; another room changes nearly every beam against every snapshot taken before it, and a
// snapshot from after a move that went unnoticed cannot vouch on its own for those after it.
#pragma once

#include <array>
#include <cstdint>

#include "controller/base/option_check.hpp"
#include "hal/frames.hpp"
#include "hal/robot_config.hpp"

namespace magellan::controller::motion {

struct StillCheckOptions {
  bool enabled = true;
  double tolerance_m = 0.10;         // two ranges of one bearing agree within this ...
  double tolerance_fraction = 0.05;  // ... plus this share of the longer one
  double align_rad = 0.01;           // headings this close count as the same bearing
  int min_beams = 8;                 // fewer compared beams decide nothing
  double min_agreement = 0.40;       // upper median of the agreements below this: moved
};

void check(const StillCheckOptions& o, const base::OptionCheck& c);

enum class StillVerdict : std::uint8_t {
  kUnchecked,  // no bearing lined up with the first set's, or too few beams to compare
  kStill,
  kMoved,
};

class StillCheck {
 public:
  static constexpr int kSnapshots = 8;  // a sweep's first aligned snapshots kept (the default
                                        // sweep takes 6)

  StillCheck(const StillCheckOptions& options, const hal::RobotConfig& robot);

  // The first snapshot: this frame's sonar ranges at turret heading turret_rad (encoder frame)
  // and its laser scan, if it has one.
  void begin(const hal::SensorFrame& f, double turret_rad);
  // Nothing to check until the next begin() (a stretch: the base moves on purpose).
  void stop() { active_ = false; }
  // A later set: compared with the earlier snapshots if its bearings line up with theirs.
  StillVerdict compare(const hal::SensorFrame& f, double turret_rad);

  // The upper median agreement of the last snapshot compared (1 before any), and the lowest of those
  // over the sweep.
  double last_agreement() const { return last_; }
  double lowest_agreement() const { return lowest_; }
  std::uint64_t state_hash() const;

 private:
  struct Snapshot {
    std::array<float, hal::kSonarCount> range{};  // by bearing slot of the first snapshot
    std::uint16_t fresh = 0;                      // slots read
  };
  // 1: the two ranges of one bearing agree, 0: they do not, -1: the beam tells nothing.
  int agree(double a, double b, double min_range, double max_range) const;
  // Share of the beams of `now` (and of the laser scan f, when it lines up) agreeing with
  // snapshot `s`; negative when fewer than min_beams were compared.
  double agreement(const Snapshot& now, const Snapshot& s, const hal::SensorFrame* laser) const;

  StillCheckOptions opt_;
  hal::SonarConfig sonar_;
  hal::LaserConfig laser_;
  bool active_ = false;
  double turret_ = 0.0;
  std::array<Snapshot, kSnapshots> snapshots_{};
  int snapshot_count_ = 0;
  std::array<float, hal::kMaxLaserRays> laser_range_{};  // the first snapshot's scan
  int laser_count_ = 0;
  double laser_turret_ = 0.0;
  double last_ = 1.0;
  double lowest_ = 1.0;
};

}  // namespace magellan::controller::motion
