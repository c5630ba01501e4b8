#include "controller/core/controller.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "hal/rng.hpp"

namespace magellan::controller::core {

namespace {
bool finite(const hal::Pose2& p) {
  return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.theta);
}
map::MapCapacity capacity_of(const ControllerOptions& o) {
  return {o.max_rooms, o.max_places, o.max_links};
}
}  // namespace

Controller::Controller(const hal::RobotConfig& robot, const ControllerOptions& options)
    : robot_(robot),
      opt_(base::validate(options, "controller option")),
      inbox_(static_cast<std::size_t>(options.inbox_capacity)),
      outbox_(static_cast<std::size_t>(options.outbox_capacity)),
      motion_(options.motion, robot.base),
      sweep_(options.sweep, robot.base),
      still_(options.sweep.still, robot),
      fuser_(options.fusion, robot),
      sonar_gate_(options.sonar_gate, options.sweep.sonar_sets * hal::kSonarCount),
      stretch_(options.stretch_capacity),
      map_(capacity_of(options), options.room_grid(), options.grid,
           match::GlobalSearch::required_block(options.recognition.search.search.window_cells)),
      scratch_grid_(options.grid),
      recognizer_(options.recognition, options.max_places, options.grid.width, options.grid.height),
      similarity_(options.recognition.rotations, options.recognition.search.search, options.max_places,
                  options.grid.width, options.grid.height),
      localizer_(options.localization, options.short_term_grids, options.grid,
                 options.room_grid().width * options.room_grid().height, robot),
      network_(options.navigation.network, options.max_places, options.max_links),
      driver_(options.navigation, robot),
      guard_(options.guard, robot),
      health_(options.health, robot) {
  // Readings of sensors judged faulty stay out of every grid.
  fuser_.exclude(&health_.mask());
  localizer_.exclude(&health_.mask());
  driver_.exclude(&health_.mask());
}

void Controller::load(const std::function<void(map::WorldMap&)>& fill) {
  if (snap_.ticks > 0) throw std::logic_error("a map can only be loaded before the first tick");
  fill(map_);
  for (const PlaceId p : map::places(map_)) map_.place_grid_changed(p);
  similarity_.stale_where_incomplete(map_);  // comparisons the store did not hold
  snap_.similarity_pending = similarity_.pending();
}

bool Controller::submit(const Command& command) { return inbox_.push(command); }

bool Controller::poll(Event& out) { return outbox_.pop(out); }

void Controller::emit(std::uint32_t command_id, Severity severity, const EventBody& body) {
  Event e;
  e.timestamp_us = snap_.timestamp_us;
  e.command_id = command_id;
  e.severity = severity;
  e.room = snap_.active_room;
  e.pose = odometry_.state().pose;
  e.body = body;
  if (!outbox_.push(e)) ++snap_.events_dropped;
}

void Controller::reject(const Command& c, RejectReason why) {
  ++snap_.commands_rejected;
  emit(c.id, Severity::kError, CommandRejected{c.type(), why});
}

void Controller::reject(const Command& c, map::Refusal why) {
  switch (why) {
    case map::Refusal::kNone: break;  // not a refusal; callers only pass real ones
    case map::Refusal::kNameMissing: return reject(c, RejectReason::kNameMissing);
    case map::Refusal::kNameTooLong: return reject(c, RejectReason::kNameTooLong);
    case map::Refusal::kNameTaken: return reject(c, RejectReason::kNameTaken);
    case map::Refusal::kUnknownRoom: return reject(c, RejectReason::kUnknownRoom);
    case map::Refusal::kUnknownPlace: return reject(c, RejectReason::kUnknownPlace);
    case map::Refusal::kSameRoom: return reject(c, RejectReason::kSameRoom);
    case map::Refusal::kSamePlace: return reject(c, RejectReason::kSamePlace);
    case map::Refusal::kBadConfidence: return reject(c, RejectReason::kBadConfidence);
    case map::Refusal::kRoomCapacity: return reject(c, RejectReason::kRoomCapacity);
    case map::Refusal::kPlaceCapacity: return reject(c, RejectReason::kPlaceCapacity);
    case map::Refusal::kLinkCapacity: return reject(c, RejectReason::kLinkCapacity);
    case map::Refusal::kTransformCapacity: return reject(c, RejectReason::kTransformCapacity);
  }
}

hal::Pose2 Controller::define_pose(const hal::Pose2& pose, hal::CommandFrame& out) {
  // The encoder frame is the pose estimate: redefine the encoders (paper 2.4). The turret
  // keeps its angle relative to the base. Both angles are defined on the encoders' own
  // resolution, the relative angle as the encoders read it, so that rounding in the backend
  // cannot change the turret's angle on the base (an error there turns every range).
  const motion::OdometryState& o = odometry_.state();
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
  driver_.moved_frame(p * o.pose.inverse());  // the obstacle memory moves with the frame
  return p;
}

void Controller::report_definition(const hal::Pose2& p, std::uint32_t id, PoseSource source) {
  // A pose from outside invalidates the short-term grids' origins.
  localizer_.reset();
  last_correction_ = {odometry_.state().distance_m, p.translation()};  // a new stretch starts
  emit(id, Severity::kInfo, PoseDefined{p, source});
}

bool Controller::sweeping_or_driving() const {
  return snap_.activity != Activity::kIdle || motion_.mode() != motion::MotionMode::kIdle;
}

void Controller::on(const Command& c, const GoToPose& m, hal::CommandFrame&) {
  if (snap_.activity != Activity::kIdle || navigating()) return reject(c, RejectReason::kBusy);
  if (!finite(m.pose)) return reject(c, RejectReason::kNotFinite);
  goal_command_id_ = c.id;
  motion_.start(m.pose, m.use_heading, snap_.timestamp_us);
}

void Controller::on(const Command&, const Stop&, hal::CommandFrame&) {
  if (navigating()) nav_finish(NavOutcome::kCancelled);
  motion_.stop();
  sweep_.cancel();
  stretch_.cancel();
  snap_.activity = Activity::kIdle;
}

void Controller::on(const Command& c, const SetPose& m, hal::CommandFrame& out) {
  if (!finite(m.pose)) return reject(c, RejectReason::kNotFinite);
  if (m.room.truncated()) return reject(c, RejectReason::kNameTooLong);
  if (!m.room.empty()) {
    map::Refusal why = map::Refusal::kNone;
    const RoomId room = map_.add_room(m.room.view(), &why);
    if (!room.valid()) return reject(c, why);
    snap_.active_room = room;
  }
  report_definition(define_pose(m.pose, out), c.id, PoseSource::kOperator);
}

void Controller::on(const Command& c, const SetRoom& m, hal::CommandFrame& out) {
  const RoomId room = map_.find_room(m.room.view());
  if (!room.valid() || m.room.truncated()) return reject(c, RejectReason::kUnknownRoom);
  if (snap_.active_room.valid() && room != snap_.active_room) {
    const auto t = map_.room_transform(snap_.active_room, room);
    if (!t) return reject(c, RejectReason::kNoTransform);
    report_definition(define_pose(*t * odometry_.state().pose, out), c.id, PoseSource::kRoomChange);
  }
  snap_.active_room = room;
  emit(c.id, Severity::kInfo, RoomChanged{room});
}

bool Controller::busy_for(const Stretch& s) const {
  // A sweep needs the base still; a stretch is taken while it drives.
  return s.scans > 0 ? snap_.activity != Activity::kIdle : sweeping_or_driving();
}

void Controller::on(const Command& c, const AddRoomViewpoint& m, hal::CommandFrame&) {
  if (busy_for(m.stretch)) return reject(c, RejectReason::kBusy);
  if (m.room.truncated()) return reject(c, RejectReason::kNameTooLong);
  map::Refusal why = map::Refusal::kNone;
  const RoomId room = map_.add_room(m.room.view(), &why);
  if (!room.valid()) return reject(c, why);
  if (m.stretch.scans != 0) return start_stretch(SweepPurpose::kRoomViewpoint, room, c, m.stretch);
  start_sweep(SweepPurpose::kRoomViewpoint, room, c);
}

void Controller::on(const Command& c, const TeachPlace& m, hal::CommandFrame&) {
  if (busy_for(m.stretch)) return reject(c, RejectReason::kBusy);
  if (m.place.empty()) return reject(c, RejectReason::kNameMissing);
  if (m.place.truncated() || m.room.truncated()) return reject(c, RejectReason::kNameTooLong);
  if (map_.find_place(m.place.view()).valid()) return reject(c, RejectReason::kNameTaken);
  if (!map_.find_room(m.room.view()).valid()) return reject(c, RejectReason::kUnknownRoom);
  if (map_.place_count() >= opt_.max_places) return reject(c, RejectReason::kPlaceCapacity);
  if (m.stretch.scans != 0) return start_stretch(SweepPurpose::kPlace, RoomId{}, c, m.stretch);
  start_sweep(SweepPurpose::kPlace, RoomId{}, c);
}

void Controller::on(const Command& c, const Recognize& m, hal::CommandFrame&) {
  if (busy_for(m.stretch)) return reject(c, RejectReason::kBusy);
  if (m.stretch.scans != 0) return start_stretch(SweepPurpose::kRecognition, RoomId{}, c, m.stretch);
  start_sweep(SweepPurpose::kRecognition, RoomId{}, c);
}

void Controller::on(const Command& c, const SetRoomTransform& m, hal::CommandFrame&) {
  if (!finite(m.from_to)) return reject(c, RejectReason::kNotFinite);
  const RoomId from = map_.find_room(m.from.view()), to = map_.find_room(m.to.view());
  if (!from.valid() || !to.valid() || m.from.truncated() || m.to.truncated())
    return reject(c, RejectReason::kUnknownRoom);
  map::Refusal why = map::Refusal::kNone;
  if (!map_.set_room_transform(from, to, m.from_to, &why)) return reject(c, why);
  emit(c.id, Severity::kInfo, RoomTransformSet{from, to});
}

void Controller::on(const Command& c, const AddLink& m, hal::CommandFrame&) {
  const PlaceId from = map_.find_place(m.from.view()), to = map_.find_place(m.to.view());
  if (!from.valid() || !to.valid() || m.from.truncated() || m.to.truncated())
    return reject(c, RejectReason::kUnknownPlace);
  map::Refusal why = map::Refusal::kNone;
  const base::LinkId link = map_.add_link(from, to, m.confidence, &why);
  if (!link.valid()) return reject(c, why);
  emit(c.id, Severity::kInfo, LinkAdded{link, from, to, map_.link(link).confidence});
}

void Controller::step_recognition(const hal::SensorFrame& frame, hal::CommandFrame& out) {
  ++snap_.job_ticks;
  snap_.job_work += opt_.job_budget_per_tick;
  if (recognizer_.step(opt_.job_budget_per_tick) == match::SearchStatus::kDone) {
    // The base has stood still while the job ran (the turret back at its start heading): an
    // answer for where the sweep was is not one for a robot carried off since.
    const bool moved = sweep_purpose_ == SweepPurpose::kRecognition &&
                       still_.compare(frame, odometry_.state().turret_rad) == motion::StillVerdict::kMoved;
    snap_.sweep_still_agreement = still_.lowest_agreement();
    if (moved) return fail_sweep(SweepFailure::kMoved);
    snap_.activity = Activity::kIdle;
    recognition_finished_ = true;
    const recognition::RecognitionResult& r = recognizer_.result();
    snap_.last_recognition = r;
    snap_.job_work = r.evaluations;
    // The pose the robot has now: its base has not moved since the sweep began.
    const hal::Pose2 pose = answer_now(r.pose_in_room);
    emit(sweep_command_.id, Severity::kInfo,
         Recognized{r, pose, r.place.valid() ? map_.place(r.place).name : Name{}});
    pending_apply_ = sweep_command_.get<Recognize>()->apply &&
                     r.status == recognition::RecognitionStatus::kRecognized;
    applied_pose_ = pose;
  }
  if (pending_apply_) {
    pending_apply_ = false;
    snap_.active_room = snap_.last_recognition.room;
    report_definition(define_pose(applied_pose_, out), sweep_command_.id, PoseSource::kRecognition);
  }
}

void Controller::step_motion(const hal::SensorFrame& frame, motion::Velocities* v) {
  motion::MotionOutcome outcome = motion::MotionOutcome::kNone;
  *v = motion_.step(odometry_.state(), frame.bumpers, &outcome);
  switch (outcome) {
    case motion::MotionOutcome::kNone: break;
    case motion::MotionOutcome::kReached:
      emit(goal_command_id_, Severity::kInfo, GoalReached{});
      break;
    case motion::MotionOutcome::kTimedOut:
      emit(goal_command_id_, Severity::kWarning, GoalFailed{GoalFailure::kTimedOut});
      break;
    case motion::MotionOutcome::kBlocked:
      emit(goal_command_id_, Severity::kWarning, GoalFailed{GoalFailure::kBlocked});
      break;
    case motion::MotionOutcome::kBumped:
      ++snap_.bumps;
      emit(goal_command_id_, Severity::kWarning, Bumped{});
      break;
  }
}

void Controller::step_localization(const hal::SensorFrame& frame, hal::CommandFrame& out) {
  const RoomId room = snap_.active_room;
  if (!room.valid() || !map_.room(room).mapped) return;  // no room grid to register on
  localizer_.fuse(odometry_.state(), frame);
  // One encoder definition per period: a command's definition this tick goes first.
  if (out.define_position || out.define_angle) return;
  // Registration is the only job while driving, so it may spend the whole tick budget.
  if (!localizer_.step(map_.room(room).grid, opt_.job_budget_per_tick)) return;
  const localization::RegistrationResult& r = localizer_.last();
  if (!r.accepted()) {
    ++nav_.rejections_in_row;
    emit(0, Severity::kInfo, RegistrationRejected{r});
    return;
  }
  nav_.rejections_in_row = 0;
  nav_.registered = true;
  nav_.registered_at_m = odometry_.state().distance_m;
  const hal::Pose2 before = odometry_.state().pose;
  const hal::Pose2 correction = localizer_.correction_for(before);
  const hal::Pose2 after = define_pose(correction * before, out);
  localizer_.corrected(after * before.inverse(), before);
  learn_translation_scale(before, after);
  emit(0, Severity::kInfo, PoseCorrected{before, after, std::hypot(after.x - before.x, after.y - before.y), r});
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

void Controller::step_similarity() {
  // Only in ticks whose budget no other job needs: recognition and registration come first.
  if (!similarity_.pending() || snap_.activity == Activity::kRecognizing || localizer_.registering()) return;
  const PlaceId done = similarity_.step(map_, opt_.job_budget_per_tick);
  if (done.valid()) emit(0, Severity::kInfo, PlaceSimilarityUpdated{done});
}

namespace {
FrameFault fault_of(FrameVerdict v) {
  switch (v) {
    case FrameVerdict::kLate: return FrameFault::kLate;
    case FrameVerdict::kNotFinite: return FrameFault::kNotFinite;
    default: return FrameFault::kNotAdvancing;
  }
}
}  // namespace

void Controller::health_event(void* self, Severity severity, const EventBody& body) {
  static_cast<Controller*>(self)->emit(0, severity, body);
}

hal::CommandFrame Controller::hold(FrameVerdict verdict, hal::CommandFrame& out) {
  ++snap_.frames_rejected;
  if (verdict != last_verdict_) emit(0, Severity::kWarning, FrameRejected{fault_of(verdict)});
  last_verdict_ = verdict;
  Command c;
  while (inbox_.pop(c)) std::visit([&](const auto& m) { on(c, m, out); }, c.body);
  if (snap_.activity == Activity::kIdle && motion_.mode() == motion::MotionMode::kIdle) held_ = {};
  stale_age_us_ = guard_.age_us();
  if (guard_.stale()) {
    if (!snap_.input_stale) emit(0, Severity::kError, InputStale{stale_age_us_});
    snap_.input_stale = true;
    return out;  // zero velocity until a frame can be used
  }
  out.translation_mps = held_.translation_mps;
  out.steering_radps = held_.steering_radps;
  out.turret_radps = held_.turret_radps;
  return out;
}

void Controller::report_input() {
  last_verdict_ = FrameVerdict::kUse;
  if (snap_.input_stale) {
    snap_.input_stale = false;
    emit(0, Severity::kInfo, InputRestored{stale_age_us_ + robot_.period_us});
  }
  if (guard_.gap_us() > 0) {
    ++snap_.frames_missed;
    emit(0, Severity::kWarning, FramesMissed{guard_.gap_us()});
  }
  if (guard_.any_dropped()) {
    ++snap_.frames_with_dropped_readings;
    emit(0, Severity::kWarning, guard_.dropped());
  }
  health_.observe(frame_, odometry_.state().distance_m, held_.turret_radps, &Controller::health_event, this);
  frame_.bumpers &= ~health_.bumpers_out();  // a stuck bumper does not steer the robot
  snap_.sonar_excluded = health_.mask().sonar;
  snap_.ir_excluded = health_.mask().ir;
  snap_.laser_rays_excluded = health_.laser_rays_out();
  snap_.laser_silent = health_.laser_silent();
  snap_.bumpers_excluded = health_.bumpers_out();
  snap_.turret_stalled = health_.turret_stalled();
}

hal::CommandFrame Controller::tick(const hal::SensorFrame& raw) {
  hal::CommandFrame out;
  out.timestamp_us = raw.timestamp_us;
  ++snap_.ticks;
  const FrameVerdict verdict = guard_.check(raw, &frame_);
  if (verdict != FrameVerdict::kUse) return hold(verdict, out);
  const hal::SensorFrame& frame = frame_;
  snap_.timestamp_us = frame.timestamp_us;
  odometry_.update(frame);
  report_input();
  driver_.sense(frame, odometry_.state().pose, odometry_.state().turret_rad);

  Command c;
  while (inbox_.pop(c)) std::visit([&](const auto& m) { on(c, m, out); }, c.body);

  motion::Velocities v;
  if (snap_.activity == Activity::kSweeping) {
    step_sweep(frame, &v);
  } else if (snap_.activity == Activity::kRecognizing) {
    step_recognition(frame, out);
  } else if (snap_.activity == Activity::kStretch) {
    // The base keeps to its goal, if it has one; localization waits as it does for a sweep.
    step_motion(frame, &v);
    step_stretch(frame);
  } else {
    if (navigating()) step_navigation(frame, out, &v);
    else step_motion(frame, &v);
    step_localization(frame, out);
    // While the base drives, the turret scans for the short-term grids (see LocalizerOptions).
    const double scan = opt_.localization.turret_scan_radps;
    const bool nav_driving = nav_.phase == NavPhase::kTraversing || nav_.phase == NavPhase::kReturning ||
                             nav_.phase == NavPhase::kShortMove || nav_.phase == NavPhase::kApproaching;
    if (opt_.localization.enabled && scan != 0.0 && snap_.active_room.valid() &&
        (motion_.mode() == motion::MotionMode::kDriving || nav_driving))
      v.turret_radps = std::clamp(scan, -robot_.base.max_turret_radps, robot_.base.max_turret_radps);
  }
  step_similarity();
  held_ = v;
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
  snap_.similarity_pending = similarity_.pending();
  snap_.nav_phase = nav_.phase;
  snap_.nav_goal = nav_.goal;
  snap_.nav_current = nav_.current;
  snap_.nav_link = nav_.link;
  return out;
}

}  // namespace magellan::controller::core
