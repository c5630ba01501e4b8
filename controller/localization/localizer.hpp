// Continuous localization (paper 2.4; docs/localization.md). Several short-term grids exist at
// once, started at staggered distances of travel; each fuses the readings of every tick at
// the current odometry pose, relative to the pose where it started (its origin). A grid is
// mature after maturity_m of travel; it is then registered against the active room grid (a
// bounded job, see Registration), and an accepted registration gives a correction that the
// controller applies by redefining the encoders, so other modules never see a jump. The grid
// is then discarded and its memory reused. Optionally the mature grid is fused into the room
// grid after a good registration (map adaptation).
#pragma once

#include <cstdint>
#include <vector>

#include "controller/base/option_check.hpp"
#include "controller/base/units.hpp"
#include "controller/grid/evidence_grid.hpp"
#include "controller/grid/sensor_fuser.hpp"
#include "controller/localization/map_adapter.hpp"
#include "controller/localization/registration.hpp"
#include "controller/motion/odometry.hpp"
#include "hal/frames.hpp"
#include "hal/robot_config.hpp"

namespace magellan::controller::localization {

inline grid::SensorFuserOptions laser_and_ir() {
  grid::SensorFuserOptions f;
  f.use_sonar = false;
  return f;
}

struct LocalizerOptions {
  bool enabled = true;                // build and register short-term grids while driving
  double maturity_m = base::inches(96);  // travel after which a grid is registered (paper 2.4)
  RegistrationOptions registration;   // search bounds and acceptance thresholds
  // Registrations rejected in a row (weak, ambiguous or failed) after which the next one
  // searches the recovery bounds (RegistrationOptions::recovery_climb); 0: never.
  int recovery_after = 3;
  // Sensor models of the short-term grids. Laser and IR only by default: the sonar ring of a
  // moving robot (wide arcs, specular echoes) registers badly against the swept room grids
  // (docs/localization.md); sonar stays selectable.
  grid::SensorFuserOptions fusion = laser_and_ir();
  // Before registration, short-term cells with less evidence than this (|log-odds - prior|,
  // 100 per nat) are set back to the prior, so that they do not score: a moving robot's
  // sonar cones leave many weakly free or weakly occupied cells that say little. 0: all score.
  int min_free_evidence = 0;
  int min_occupied_evidence = 0;
  // Turret rate while the base drives (rad/s, the sign its direction; 0: the turret follows
  // the steering). Turning the turret sweeps the narrow laser around, so a short-term grid
  // sees walls on every side instead of a 10 degree strip ahead. Base motion is unaffected
  // (synchro drive).
  double turret_scan_radps = hal::deg_to_rad(90.0);
  // Fractions of an accepted registration's offset (at the robot) that are applied: below 1
  // a correction averages over successive registrations instead of taking each one's noise.
  double translation_gain = 1.0;
  double rotation_gain = 1.0;
  // Learn the encoders' translation scale from accepted corrections: the component of each
  // correction along the way travelled since the previous one, over that distance, nudges
  // the scale by this gain (0: off). A wheel a few per cent larger than nominal makes every
  // stretch without a good registration (a corridor, a crowd) drift by as many per cent
  // (docs/localization.md gives the error with and without).
  double scale_gain = 0.05;
  double max_scale_error = 0.1;  // the scale stays within 1 -+ this
  // Fuse accepted short-term grids into the room grid (`magellan localize --adapt on`). Off
  // by default: it changes the error by no more than the seeds do (docs/localization.md), so
  // the taught map is not rewritten unasked.
  bool adapt_map = false;
  MapAdaptationOptions adaptation;
};

// Limits of every field (base::OptionCheck).
void check(const LocalizerOptions& o, const base::OptionCheck& c);

struct LocalizerStats {
  std::uint64_t grids_started = 0;
  std::uint64_t accepted = 0;
  std::uint64_t rejected = 0;  // featureless, weak, ambiguous or failed
  std::uint64_t dropped = 0;   // grids discarded unregistered by a reset
  std::uint64_t adapted_cells = 0;
  std::uint64_t adapted_state_changes = 0;  // of those, cells whose state changed
  std::uint64_t recoveries = 0;     // registrations searched within the recovery bounds
  std::uint64_t recovered = 0;      // ... and accepted
  std::uint64_t partial = 0;        // accepted along one axis only (RegistrationStatus::kPartial)
  double correction_sum_m = 0.0;    // sum of accepted corrections' translations at the robot
  double correction_sum_rad = 0.0;  // ... and of their |rotation|
};

class Localizer {
 public:
  // Reserves `grids` short-term grids of the given geometry, the registration job, and (with
  // adaptation on) the votes for room grids of room_cells cells. Throws std::invalid_argument
  // on invalid options.
  Localizer(const LocalizerOptions& options, int grids, const grid::EvidenceGridOptions& grid,
            int room_cells, const hal::RobotConfig& robot);
  Localizer(const Localizer&) = delete;
  Localizer& operator=(const Localizer&) = delete;

  // Drops every short-term grid and a registration in progress: the pose was redefined from
  // outside (set pose, recognition, room change) and the grids' origins no longer hold.
  void reset();
  // One tick's readings at the odometry pose: starts grids on the staggered schedule, fuses
  // into each live grid, queues grids that matured for registration.
  void fuse(const motion::OdometryState& odo, const hal::SensorFrame& frame);
  // Advances a registration against `room` (the active room grid) by at most work_budget
  // work units. Returns true when one finished in this call; last() holds it. With adaptation
  // on, an accepted grid has been fused into `room` when this returns.
  bool step(grid::EvidenceGrid& room, std::int64_t work_budget);
  // Tells the localizer the controller applied `correction` (left-composed on the pose): the
  // origins of the live grids move with the encoder frame.
  void corrected(const hal::Pose2& correction, const hal::Pose2& pose_before);
  // The correction to left-compose on `pose` for the last accepted registration, with the
  // gains applied to its offset at the robot.
  hal::Pose2 correction_for(const hal::Pose2& pose) const;

  // Leaves the readings `mask` marks out of the short-term grids (SensorFuser::exclude).
  void exclude(const grid::SensorMask* mask) { fuser_.exclude(mask); }

  bool registering() const { return job_slot_ >= 0; }
  int live_grids() const;
  // One short-term grid as a console shows it maturing: whether it is live, being registered,
  // where it is centred (room frame) and the odometry distance at which it started.
  struct SlotView {
    bool live = false;
    bool registering = false;
    hal::Pose2 origin;
    double start_distance_m = 0.0;
  };
  int slot_count() const { return static_cast<int>(slots_.size()); }
  SlotView slot(int i) const;
  const RegistrationResult& last() const { return registration_.result(); }
  const LocalizerStats& stats() const { return stats_; }
  const LocalizerOptions& options() const { return options_; }
  const grid::EvidenceGrid& grid(int slot) const { return slots_[slot].grid; }
  std::uint64_t state_hash() const;

 private:
  enum class SlotState : std::uint8_t { kFree, kBuilding, kMature, kRegistering };
  struct Slot {
    grid::EvidenceGrid grid;
    hal::Pose2 origin;          // odometry pose the grid is centred on (room frame)
    double start_distance = 0;  // odometry distance when it started
    SlotState state = SlotState::kFree;
  };

  void threshold(grid::EvidenceGrid& g) const;

  LocalizerOptions options_;
  grid::SensorFuser fuser_;
  std::vector<Slot> slots_;
  Registration registration_;
  int job_slot_ = -1;
  double next_start_ = 0.0;  // odometry distance at which the next grid starts
  bool scheduled_ = false;   // next_start_ is set (false right after a reset)
  int rejected_in_row_ = 0;  // registrations rejected since the last accepted one
  AdaptationMemory memory_;  // adaptation votes of the room grid last adapted
  const grid::EvidenceGrid* memory_room_ = nullptr;
  LocalizerStats stats_;
};

}  // namespace magellan::controller::localization
