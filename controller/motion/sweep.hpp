// The sensor sweep of paper 3.1: with the base still, the turret steps through 11 sonar sets
// at 2 degree intervals over 22 degrees (the width of a sonar cone, so specular and direct
// echoes both get their chance), then 36 laser sets at 10 degree intervals over 360 degrees.
// The sweep is a sequence of ticks; at each set it asks its owner to fuse the current frame.
#pragma once

#include <cstdint>

#include "controller/base/option_check.hpp"
#include "controller/motion/goto_pose.hpp"
#include "controller/motion/odometry.hpp"
#include "controller/motion/still_check.hpp"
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
  // A turret commanded at stall_rate_radps or more that moved less than stall_motion_rad (a
  // third of the Nomad's 0.1 deg encoder count) in each of stall_ticks periods in a row is
  // stalled: the sweep fails then (after 1 s), not after max_ticks. A working turret moves
  // several counts per period at that rate.
  int stall_ticks = 10;
  double stall_rate_radps = 0.05;
  double stall_motion_rad = 0.0005;
  // The base must not move during a sweep (a robot pushed or carried away halfway): the ranges
  // at bearings the turret comes back to are compared with the first set's (StillCheck).
  StillCheckOptions still;
};

// Limits of every field (base::OptionCheck).
void check(const SweepOptions& o, const base::OptionCheck& c);

enum class SweepAction : std::uint8_t {
  kMoving,     // turret on its way; nothing to fuse
  kFuseSonar,  // fuse this frame's sonar and IR readings
  kFuseLaser,  // fuse this frame's laser scan
  kDone,       // finished; the turret is back at the start heading
  kFailed,     // the turret did not reach a set in max_ticks, or stalled (Sweep::stalled)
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

  // Whether the last failure was a stalled turret (else it timed out).
  bool stalled() const { return stalled_; }
  int sets_taken() const { return sets_taken_; }
  int ticks() const { return ticks_; }
  int total_sets() const { return opt_.sonar_sets + opt_.laser_sets; }
  std::uint64_t state_hash() const;

 private:
  double target() const;
  // Counts the periods the turret, commanded to turn, did not; true once it is stalled.
  bool stall(const OdometryState& odo);

  SweepOptions opt_;
  hal::BaseConfig base_;
  bool active_ = false;
  double start_turret_ = 0.0;
  int set_ = 0;        // index of the set being approached; sonar sets first
  int still_ = 0;      // consecutive settled ticks at the current set
  int sets_taken_ = 0;
  int ticks_ = 0;
  bool returning_ = false;
  double commanded_radps_ = 0.0;  // turret rate asked for in the last period
  double last_turret_ = 0.0;      // and the turret heading then
  int unmoved_ = 0;               // periods in a row the turret did not follow
  bool stalled_ = false;
};

}  // namespace magellan::controller::motion
