// The controller's sweeps (paper 3.1) and their counterpart for a laser fixed to the base,
// stretches of travel: starting them, stepping them, and what a finished one teaches.
#include <algorithm>

#include "controller/core/controller.hpp"

namespace magellan::controller::core {

void Controller::start_sweep(SweepPurpose purpose, RoomId target, const Command& c) {
  sweep_purpose_ = purpose;
  sweep_target_ = target;
  sweep_command_ = c;
  sweep_frame_ = odometry_.state().pose;  // place and recognition grids are centred here
  if (purpose != SweepPurpose::kRoomViewpoint) scratch_grid_.clear();
  localizer_.reset();  // the robot stops; a viewpoint sweep also changes a room grid
  // The base stays put for the sweep: its centre in the target grid's frame.
  const grid::TurretPose at = sweep_pose(odometry_.state());
  sonar_gate_.begin({at.x_m, at.y_m});
  sweep_.start(odometry_.state());
  snap_.activity = Activity::kSweeping;
  snap_.sweep_sets_taken = 0;
  snap_.sweep_sets_total = sweep_.total_sets();
  snap_.sweep_ticks = 0;
  snap_.sweep_sonar_readings = 0;
  snap_.sweep_sonar_dropped = 0;
  snap_.sweep_still_agreement = 1.0;
  sweep_laser_rays_ = 0;
}

bool Controller::no_laser_in_sweep() const {
  return robot_.laser.rays > 0 && opt_.sweep.laser_sets > 0 && opt_.fusion.use_laser && sweep_laser_rays_ == 0;
}

grid::TurretPose Controller::sweep_pose(const motion::OdometryState& o) const {
  // Room grids are centred on the room frame, which is the pose estimate's frame; place and
  // recognition grids on the pose where the sweep started.
  if (sweep_purpose_ == SweepPurpose::kRoomViewpoint) return {o.pose.x, o.pose.y, o.turret_rad};
  const hal::Vec2 p = sweep_frame_.inverse().apply(o.pose.translation());
  return {p.x, p.y, hal::wrap_angle(o.turret_rad - sweep_frame_.theta)};
}

void Controller::step_sweep(const hal::SensorFrame& frame, motion::Velocities* v) {
  const motion::OdometryState& o = odometry_.state();
  const motion::SweepAction a = sweep_.step(o, v);
  snap_.sweep_sets_taken = sweep_.sets_taken();
  snap_.sweep_ticks = sweep_.ticks();
  grid::EvidenceGrid* target = sweep_purpose_ == SweepPurpose::kRoomViewpoint
                                   ? &map_.room(sweep_target_).grid
                                   : &scratch_grid_;
  grid::SonarGate* gate = opt_.sonar_gate.enabled ? &sonar_gate_ : nullptr;
  if (a == motion::SweepAction::kFuseSonar || a == motion::SweepAction::kFuseLaser || a == motion::SweepAction::kDone) {
    // Every set, and the turret back at the start: the ranges where the bearings meet the
    // first set's again tell whether the base is still where the sweep began.
    const bool first = sweep_.sets_taken() == 1 && a != motion::SweepAction::kDone;
    if (first) still_.begin(frame, o.turret_rad);
    const bool moved = !first && still_.compare(frame, o.turret_rad) == motion::StillVerdict::kMoved;
    snap_.sweep_still_agreement = still_.lowest_agreement();
    if (moved) {
      sweep_.cancel();
      return fail_sweep(SweepFailure::kMoved);
    }
  }
  if (a == motion::SweepAction::kFuseSonar || a == motion::SweepAction::kFuseLaser) {
    // Paper 3.1: sonar (with IR) sets and laser sets are taken at their own turret steps.
    hal::SensorFrame f = frame;
    if (a == motion::SweepAction::kFuseSonar) {
      f.laser_count = 0;
    } else {
      f.sonar_fresh = 0;
      f.ir_fresh = 0;
    }
    sweep_laser_rays_ += fuser_.fuse(*target, sweep_pose(o), f, gate).laser;
  } else if (a == motion::SweepAction::kDone && no_laser_in_sweep()) {
    // Every laser set came without a usable scan (the laser silent or judged faulty): a grid
    // of sonar alone is not what the map holds, and recognition on it can be confidently wrong.
    fail_sweep(SweepFailure::kNoLaser);
  } else if (a == motion::SweepAction::kDone) {
    if (gate != nullptr) {
      const grid::SonarGateCounts n = gate->fuse(*target, fuser_.sonar(), health_.mask().sonar);
      snap_.sweep_sonar_readings = n.fused + n.dropped;
      snap_.sweep_sonar_dropped = n.dropped;
    }
    finish_sweep();
  } else if (a == motion::SweepAction::kFailed) {
    fail_sweep(sweep_.stalled() ? SweepFailure::kTurretStalled : SweepFailure::kTimedOut);
  }
}

void Controller::fail_sweep(SweepFailure why) {
  snap_.activity = Activity::kIdle;
  if (navigating() && sweep_purpose_ == SweepPurpose::kRecognition) {
    snap_.last_recognition = {};
    snap_.last_recognition.status = recognition::RecognitionStatus::kUnknown;
    recognition_finished_ = true;  // the executive takes it as no answer
  }
  emit(sweep_command_.id, Severity::kError, SweepFailed{why});
}

void Controller::start_stretch(SweepPurpose purpose, RoomId target, const Command& c,
                               const Stretch& s) {
  const bool ok = purpose == SweepPurpose::kRoomViewpoint
                      ? stretch_.start_in_frame(s.scans, {})  // the room frame
                      : stretch_.start_centred(s.scans, s.centre);
  if (!ok) return reject(c, RejectReason::kBadStretch);
  sweep_purpose_ = purpose;
  sweep_target_ = target;
  sweep_command_ = c;
  if (purpose != SweepPurpose::kRoomViewpoint) scratch_grid_.clear();
  localizer_.reset();  // as for a sweep: a room stretch changes a room grid
  still_.stop();       // the base travels through a stretch
  snap_.activity = Activity::kStretch;
  snap_.sweep_sets_taken = 0;
  snap_.sweep_sets_total = s.scans;
  snap_.sweep_ticks = 0;
  snap_.sweep_sonar_readings = 0;
  snap_.sweep_sonar_dropped = 0;
}

void Controller::step_stretch(const hal::SensorFrame& frame) {
  const motion::OdometryState& o = odometry_.state();
  grid::EvidenceGrid& target = sweep_purpose_ == SweepPurpose::kRoomViewpoint
                                   ? map_.room(sweep_target_).grid
                                   : scratch_grid_;
  ++snap_.sweep_ticks;
  const bool done = stretch_.step(frame, o.pose, o.turret_rad, fuser_, target);
  snap_.sweep_sets_taken = stretch_.taken();
  if (!done) return;
  // Place and recognition grids are centred on the robot at the centre scan.
  if (sweep_purpose_ != SweepPurpose::kRoomViewpoint) sweep_frame_ = stretch_.frame();
  finish_sweep();
}

void Controller::finish_sweep() {
  snap_.activity = Activity::kIdle;
  switch (sweep_purpose_) {
    case SweepPurpose::kRoomViewpoint: {
      map::Room& room = map_.room(sweep_target_);
      ++room.viewpoints;
      room.mapped = true;
      emit(sweep_command_.id, Severity::kInfo, ViewpointAdded{sweep_target_});
      break;
    }
    case SweepPurpose::kPlace: {
      const TeachPlace& m = *sweep_command_.get<TeachPlace>();
      const RoomId room = map_.find_room(m.room.view());
      map::Refusal why = map::Refusal::kNone;
      const PlaceId place = map_.add_place(m.place.view(), room, sweep_frame_, &why);
      if (!place.valid()) return reject(sweep_command_, why);
      map_.place(place).grid.copy_from(scratch_grid_);
      map_.place_grid_changed(place);
      similarity_.place_changed(place, map_.place_count());
      emit(sweep_command_.id, Severity::kInfo,
           PlaceTaught{place, room, sweep_frame_, map_.place(place).name});
      break;
    }
    case SweepPurpose::kRecognition: {
      const Recognize& m = *sweep_command_.get<Recognize>();
      recognition::PosePrior prior;
      if (m.use_pose_prior && snap_.active_room.valid())
        prior = {true, snap_.active_room, sweep_frame_, m.prior_sigma_m, prior.sigma_rad};
      recognizer_.start(scratch_grid_, map_,
                        m.use_heading_prior ? std::optional<double>(m.heading_prior_rad) : std::nullopt,
                        prior);
      snap_.activity = Activity::kRecognizing;
      snap_.job_work = 0;
      snap_.job_ticks = 0;
      break;
    }
  }
}

}  // namespace magellan::controller::core
