// The sensor sweep of paper 3.1: with the base still, the turret steps through 11 sonar sets
// at 2 degree intervals over 22 degrees (the width of a sonar cone, so specular and direct
// echoes both get their chance), then 36 laser sets at 10 degree intervals over 360 degrees.
// The sweep is a sequence of ticks; at each set it asks its owner to fuse the current frame.
#pragma once

#include <cstdint>

#include "controller/base/option_check.hpp"
#include "controller/motion/goto_pose.hpp"
#include "controller/motion/odometry.hpp"
#include "hal/robot_config.hpp"

namespace magellan::controller::motion {

struct SweepOptions {
  int sonar_sets = 11;               // sonar (and IR) sets per sweep
  double sonar_step_rad = 0.0349066; // 2 deg between sonar sets
  int laser_sets = 36;               // laser sets per sweep
  double laser_step_rad = 0.174533;  // 10 deg between laser sets
  double settle_tolerance_rad = 0.003;  // turret within this of its target counts as there
  double turret_gain = 4.0;          // turret rate per rad of error (1/s)
  int settle_ticks = 1;              // still ticks before a set is taken (echoes of the move die)
  int max_ticks = 3000;              // a sweep that takes longer than this is abandoned
};

// Limits of every field (base::OptionCheck).
void check(const SweepOptions& o, const base::OptionCheck& c);

enum class SweepAction : std::uint8_t {
  kMoving,     // turret on its way; nothing to fuse
  kFuseSonar,  // fuse this frame's sonar and IR readings
  kFuseLaser,  // fuse this frame's laser scan
  kDone,       // finished; the turret is back at the start heading
  kFailed,     // the turret did not reach a set in max_ticks
};

class Sweep {
 public:
  Sweep(const SweepOptions& options, const hal::BaseConfig& base);

  // Starts at the current turret heading.
  void start(const OdometryState& odo);
  void cancel() { active_ = false; }
  bool active() const { return active_; }
  // One period: the turret velocity to command and what to do with this frame.
  SweepAction step(const OdometryState& odo, Velocities* out);

  int sets_taken() const { return sets_taken_; }
  int ticks() const { return ticks_; }
  int total_sets() const { return opt_.sonar_sets + opt_.laser_sets; }
  std::uint64_t state_hash() const;

 private:
  double target() const;

  SweepOptions opt_;
  hal::BaseConfig base_;
  bool active_ = false;
  double start_turret_ = 0.0;
  int set_ = 0;        // index of the set being approached; sonar sets first
  int still_ = 0;      // consecutive settled ticks at the current set
  int sets_taken_ = 0;
  int ticks_ = 0;
  bool returning_ = false;
};

}  // namespace magellan::controller::motion
