#include "controller/core/controller.hpp"

#include <algorithm>
#include <cmath>

#include "hal/rng.hpp"

namespace magellan::controller::core {

namespace {
const ControllerOptions& validated(const ControllerOptions& o) {
  o.validate();
  return o;
}
bool finite(const hal::Pose2& p) {
  return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.theta);
}
}  // namespace

Controller::Controller(const hal::RobotConfig& robot, const ControllerOptions& options)
    : robot_(robot),
      opt_(validated(options)),
      inbox_(static_cast<std::size_t>(options.inbox_capacity)),
      outbox_(static_cast<std::size_t>(options.outbox_capacity)),
      motion_(options.motion, robot.base),
      sweep_(options.sweep, robot.base),
      fuser_(options.fusion, robot),
      sonar_gate_(options.sonar_gate, options.sweep.sonar_sets * hal::kSonarCount),
      map_(options.max_rooms, options.max_places, options.max_links, options.grid,
           match::GlobalSearch::required_block(options.recognition.search.search.window_cells)),
      scratch_grid_(options.grid),
      recognizer_(options.recognition, options.max_places, options.grid.width, options.grid.height),
      localizer_(options.localization, options.short_term_grids, options.grid, robot) {}

bool Controller::submit(const Command& command) { return inbox_.push(command); }

bool Controller::poll(Event& out) { return outbox_.pop(out); }

Event Controller::event(EventType type, std::uint32_t command_id) const {
  Event e;
  e.type = type;
  e.timestamp_us = snap_.timestamp_us;
  e.command_id = command_id;
  e.pose = odometry_.state().pose;
  e.room = snap_.active_room;
  return e;
}

void Controller::emit(const Event& e) {
  if (!outbox_.push(e)) ++snap_.events_dropped;
}

void Controller::reject(const Command& c, const char* why) {
  ++snap_.commands_rejected;
  Event e = event(EventType::kCommandRejected, c.id);
  e.name = Name(why);
  emit(e);
}

hal::Pose2 Controller::define_pose(const hal::Pose2& pose, std::uint32_t id, hal::CommandFrame& out,
                                   EventType type) {
  // The encoder frame is the pose estimate: redefine the encoders (paper 2.4). The turret
  // keeps its angle relative to the base. Both angles are defined on the encoders' own
  // resolution, the relative angle as the encoders read it, so that rounding in the backend
  // cannot change the turret's angle on the base (an error there turns every range).
  const OdometryState& o = odometry_.state();
  const double q = robot_.base.angle_resolution_rad;
  auto snap = [q](double a) { return q > 0.0 ? std::round(a / q) * q : a; };
  hal::Pose2 p = pose;
  p.theta = hal::wrap_angle(snap(pose.theta));
  const double turret = p.theta + snap(hal::wrap_angle(o.turret_rad - o.pose.theta));
  out.define_position = true;
  out.define_x_m = p.x;
  out.define_y_m = p.y;
  out.define_angle = true;
  out.define_steering_rad = hal::wrap_angle_positive(p.theta);
  out.define_turret_rad = hal::wrap_angle_positive(turret);
  odometry_.expect_definition(p, turret);
  // A pose from outside invalidates the short-term grids' origins; a correction moves them.
  if (type == EventType::kPoseCorrected) return p;
  localizer_.reset();
  last_correction_ = {o.distance_m, p.translation()};  // a new frame: the stretch starts here
  Event e = event(type, id);
  e.pose = p;
  emit(e);
  return p;
}

void Controller::handle(const Command& c, hal::CommandFrame& out) {
  const bool busy = snap_.activity != Activity::kIdle;
  const char* why = nullptr;
  switch (c.type) {
    case CommandType::kGoToPose:
      if (busy) return reject(c, "busy with a sweep or recognition");
      if (!finite(c.pose)) return reject(c, "goal pose is not finite");
      goal_command_id_ = c.id;
      motion_.start(c.pose, c.use_heading, snap_.timestamp_us);
      break;
    case CommandType::kStop:
      motion_.stop();
      sweep_.cancel();
      snap_.activity = Activity::kIdle;
      break;
    case CommandType::kSetPose: {
      if (!finite(c.pose)) return reject(c, "pose is not finite");
      if (!c.name.empty()) {
        const int room = map_.add_room(c.name.view(), &why);
        if (room < 0) return reject(c, why);
        snap_.active_room = room;
      }
      define_pose(c.pose, c.id, out);
      break;
    }
    case CommandType::kSetRoom: {
      const int room = map_.find_room(c.name.view());
      if (room < 0) return reject(c, "unknown room");
      if (snap_.active_room >= 0 && room != snap_.active_room) {
        const auto t = map_.room_transform(snap_.active_room, room);
        if (!t) return reject(c, "no transform between the rooms");
        define_pose(*t * odometry_.state().pose, c.id, out);
      }
      snap_.active_room = room;
      Event e = event(EventType::kRoomChanged, c.id);
      emit(e);
      break;
    }
    case CommandType::kAddRoomViewpoint: {
      if (busy || motion_.mode() != MotionMode::kIdle) return reject(c, "busy");
      const int room = map_.add_room(c.name.view(), &why);
      if (room < 0) return reject(c, why);
      start_sweep(SweepPurpose::kRoomViewpoint, room, c);
      break;
    }
    case CommandType::kTeachPlace: {
      if (busy || motion_.mode() != MotionMode::kIdle) return reject(c, "busy");
      if (c.name.empty()) return reject(c, "place name missing");
      if (map_.find_place(c.name.view()) >= 0) return reject(c, "a place of that name exists");
      if (map_.find_room(c.room.view()) < 0) return reject(c, "unknown room");
      if (map_.place_count() >= opt_.max_places) return reject(c, "place capacity (max_places) reached");
      start_sweep(SweepPurpose::kPlace, -1, c);
      break;
    }
    case CommandType::kRecognize:
      if (busy || motion_.mode() != MotionMode::kIdle) return reject(c, "busy");
      start_sweep(SweepPurpose::kRecognition, -1, c);
      break;
  }
}

void Controller::start_sweep(SweepPurpose purpose, int target, const Command& c) {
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
  snap_.sweep_ticks = 0;
  snap_.sweep_sonar_readings = 0;
  snap_.sweep_sonar_dropped = 0;
}

grid::TurretPose Controller::sweep_pose(const OdometryState& o) const {
  // Room grids are centred on the room frame, which is the pose estimate's frame; place and
  // recognition grids on the pose where the sweep started.
  if (sweep_purpose_ == SweepPurpose::kRoomViewpoint) return {o.pose.x, o.pose.y, o.turret_rad};
  const hal::Vec2 p = sweep_frame_.inverse().apply(o.pose.translation());
  return {p.x, p.y, hal::wrap_angle(o.turret_rad - sweep_frame_.theta)};
}

void Controller::step_sweep(const hal::SensorFrame& frame, Velocities* v) {
  const OdometryState& o = odometry_.state();
  const SweepAction a = sweep_.step(o, v);
  snap_.sweep_sets_taken = sweep_.sets_taken();
  snap_.sweep_ticks = sweep_.ticks();
  grid::EvidenceGrid* target = sweep_purpose_ == SweepPurpose::kRoomViewpoint
                                   ? &map_.room(sweep_target_).grid
                                   : &scratch_grid_;
  grid::SonarGate* gate = opt_.sonar_gate.enabled ? &sonar_gate_ : nullptr;
  if (a == SweepAction::kFuseSonar || a == SweepAction::kFuseLaser) {
    // Paper 3.1: sonar (with IR) sets and laser sets are taken at their own turret steps.
    hal::SensorFrame f = frame;
    if (a == SweepAction::kFuseSonar) {
      f.laser_count = 0;
    } else {
      f.sonar_fresh = 0;
      f.ir_fresh = 0;
    }
    fuser_.fuse(*target, sweep_pose(o), f, gate);
  } else if (a == SweepAction::kDone) {
    if (gate != nullptr) {
      const grid::SonarGateCounts n = gate->fuse(*target, fuser_.sonar());
      snap_.sweep_sonar_readings = n.fused + n.dropped;
      snap_.sweep_sonar_dropped = n.dropped;
    }
    finish_sweep();
  } else if (a == SweepAction::kFailed) {
    snap_.activity = Activity::kIdle;
    emit(event(EventType::kSweepFailed, sweep_command_.id));
  }
}

void Controller::finish_sweep() {
  snap_.activity = Activity::kIdle;
  const char* why = nullptr;
  switch (sweep_purpose_) {
    case SweepPurpose::kRoomViewpoint: {
      ++map_.room(sweep_target_).viewpoints;
      map_.room(sweep_target_).mapped = true;
      Event e = event(EventType::kViewpointAdded, sweep_command_.id);
      e.room = sweep_target_;
      emit(e);
      break;
    }
    case SweepPurpose::kPlace: {
      const int room = map_.find_room(sweep_command_.room.view());
      const int place = map_.add_place(sweep_command_.name.view(), room, sweep_frame_, &why);
      if (place < 0) return reject(sweep_command_, why);
      map_.place(place).grid.copy_from(scratch_grid_);
      map_.place_grid_changed(place);
      Event e = event(EventType::kPlaceTaught, sweep_command_.id);
      e.pose = sweep_frame_;
      e.room = room;
      e.place = place;
      e.name = map_.place(place).name;
      emit(e);
      break;
    }
    case SweepPurpose::kRecognition:
      recognizer_.start(scratch_grid_, map_,
                        sweep_command_.use_heading
                            ? std::optional<double>(sweep_command_.heading_prior_rad)
                            : std::nullopt);
      snap_.activity = Activity::kRecognizing;
      snap_.job_work = 0;
      snap_.job_ticks = 0;
      break;
  }
}

void Controller::step_recognition() {
  ++snap_.job_ticks;
  snap_.job_work += opt_.job_budget_per_tick;
  if (recognizer_.step(opt_.job_budget_per_tick) != match::SearchStatus::kDone) return;
  snap_.activity = Activity::kIdle;
  const recognition::RecognitionResult& r = recognizer_.result();
  snap_.last_recognition = r;
  snap_.job_work = r.evaluations;
  Event e = event(EventType::kRecognized, sweep_command_.id);
  e.status = static_cast<int>(r.status);
  e.place = r.place;
  e.room = r.room;
  e.score = r.score;
  e.margin = r.margin;
  e.value = r.agreement;
  // The pose the robot has now: its base has not moved since the sweep began.
  e.pose = r.pose_in_room * (sweep_frame_.inverse() * odometry_.state().pose);
  if (r.place >= 0) e.name = map_.place(r.place).name;
  emit(e);
  pending_apply_ = sweep_command_.apply && r.status == recognition::RecognitionStatus::kRecognized;
  applied_pose_ = e.pose;
}

void Controller::step_localization(const hal::SensorFrame& frame, hal::CommandFrame& out) {
  const int room = snap_.active_room;
  if (room < 0 || !map_.room(room).mapped) return;  // no room grid to register on
  localizer_.fuse(odometry_.state(), frame);
  // One encoder definition per period: a command's definition this tick goes first.
  if (out.define_position || out.define_angle) return;
  // Registration is the only job while driving, so it may spend the whole tick budget.
  if (!localizer_.step(map_.room(room).grid, opt_.job_budget_per_tick)) return;
  const localization::RegistrationResult& r = localizer_.last();
  if (!r.accepted()) {
    Event e = event(EventType::kRegistrationRejected, 0);
    e.status = static_cast<int>(r.status);
    e.score = r.score;
    e.margin = r.margin;
    e.value = r.agreement;
    e.name = Name(localization::to_string(r.status));
    emit(e);
    return;
  }
  const hal::Pose2 before = odometry_.state().pose;
  const hal::Pose2 correction = localizer_.correction_for(before);
  const hal::Pose2 after = define_pose(correction * before, 0, out, EventType::kPoseCorrected);
  localizer_.corrected(after * before.inverse(), before);
  learn_translation_scale(before, after);
  Event e = event(EventType::kPoseCorrected, 0);
  e.pose = after;
  e.score = r.score;
  e.margin = r.margin;
  e.value = std::hypot(after.x - before.x, after.y - before.y);
  emit(e);
}

void Controller::learn_translation_scale(const hal::Pose2& before, const hal::Pose2& after) {
  const localization::LocalizerOptions& lo = opt_.localization;
  const double travelled = odometry_.state().distance_m - last_correction_.distance;
  const hal::Vec2 way = before.translation() - last_correction_.position;
  last_correction_ = {odometry_.state().distance_m, after.translation()};
  // A straight stretch of useful length: a short one is all noise, a long one or a winding
  // one has more than the scale in its error.
  const double len = way.norm();
  if (lo.scale_gain <= 0.0 || travelled < 0.5 || travelled > 4.0 || len < 0.9 * travelled) return;
  const hal::Vec2 c = after.translation() - before.translation();
  const double ratio = (c.x * way.x + c.y * way.y) / (len * travelled);
  const double s = odometry_.translation_scale() *
                   (1.0 + lo.scale_gain * std::clamp(ratio, -lo.max_scale_error, lo.max_scale_error));
  odometry_.set_translation_scale(std::clamp(s, 1.0 - lo.max_scale_error, 1.0 + lo.max_scale_error));
}

hal::CommandFrame Controller::tick(const hal::SensorFrame& frame) {
  hal::CommandFrame out;
  out.timestamp_us = frame.timestamp_us;
  snap_.timestamp_us = frame.timestamp_us;
  ++snap_.ticks;
  odometry_.update(frame);

  Command c;
  while (inbox_.pop(c)) handle(c, out);

  Velocities v;
  if (snap_.activity == Activity::kSweeping) {
    step_sweep(frame, &v);
  } else if (snap_.activity == Activity::kRecognizing) {
    step_recognition();
    if (pending_apply_) {
      pending_apply_ = false;
      snap_.active_room = snap_.last_recognition.room;
      define_pose(applied_pose_, sweep_command_.id, out);
    }
  } else {
    MotionOutcome outcome = MotionOutcome::kNone;
    v = motion_.step(odometry_.state(), frame.bumpers, &outcome);
    switch (outcome) {
      case MotionOutcome::kNone: break;
      case MotionOutcome::kReached:
        emit(event(EventType::kGoalReached, goal_command_id_));
        break;
      case MotionOutcome::kTimedOut:
      case MotionOutcome::kBlocked: {
        Event e = event(EventType::kGoalFailed, goal_command_id_);
        e.value = outcome == MotionOutcome::kBlocked ? 1.0 : 0.0;
        emit(e);
        break;
      }
      case MotionOutcome::kBumped:
        ++snap_.bumps;
        emit(event(EventType::kBumped, goal_command_id_));
        break;
    }
    step_localization(frame, out);
    // While the base drives, the turret scans for the short-term grids (see LocalizerOptions).
    const double scan = opt_.localization.turret_scan_radps;
    if (opt_.localization.enabled && scan != 0.0 && snap_.active_room >= 0 &&
        motion_.mode() == MotionMode::kDriving)
      v.turret_radps = std::clamp(scan, -robot_.base.max_turret_radps, robot_.base.max_turret_radps);
  }
  out.translation_mps = v.translation_mps;
  out.steering_radps = v.steering_radps;
  out.turret_radps = v.turret_radps;

  snap_.odometry = odometry_.state();
  snap_.translation_scale = odometry_.translation_scale();
  snap_.motion = motion_.mode();
  snap_.goal = motion_.goal();
  snap_.short_term_grids_live = localizer_.live_grids();
  snap_.registrations_accepted = localizer_.stats().accepted;
  snap_.registrations_rejected = localizer_.stats().rejected;
  return out;
}

std::uint64_t Controller::state_hash() const {
  hal::Fnv1a h;
  const OdometryState& o = snap_.odometry;
  h.add(o.pose.x);
  h.add(o.pose.y);
  h.add(o.pose.theta);
  h.add(o.turret_rad);
  h.add(o.distance_m);
  h.add(snap_.ticks);
  h.add(snap_.active_room);
  h.add(static_cast<int>(snap_.activity));
  h.add(static_cast<int>(snap_.motion));
  h.add(snap_.goal.x);
  h.add(snap_.goal.y);
  h.add(snap_.goal.theta);
  h.add(motion_.bumps());
  h.add(inbox_.size());
  h.add(outbox_.size());
  h.add(map_.state_hash());
  h.add(scratch_grid_.state_hash());
  h.add(localizer_.state_hash());
  h.add(odometry_.translation_scale());
  h.add(last_correction_.distance);
  return h.value();
}

}  // namespace magellan::controller::core
