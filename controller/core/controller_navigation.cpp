// The navigation executive (paper 2.5; the experiments of paper 3): a state machine stepped
// inside the tick. NavigateTo starts it with a global recognition where the robot stands;
// then plan, traverse, halt at odometric arrival, confirm by recognition, learn, next link;
// after a failure the robot returns to the nearer place of the link, recognizes with its
// pose as a prior and re-plans; when localization keeps rejecting registrations or an
// arrival's recognition disagrees, it stops, recognizes globally and goes on from the
// answer. Every step leaves as an event.
#include <algorithm>
#include <cmath>

#include "controller/core/controller.hpp"

namespace magellan::controller::core {

void check(const ExecutiveOptions& o, const base::OptionCheck& c) {
  c.range("arrive_m", o.arrive_m, 0.01, 1.0);
  c.range("near_m", o.near_m, o.arrive_m, 5.0);
  c.range("near_progress_m", o.near_progress_m, 0.001, 1.0);
  c.range("near_stall_s", o.near_stall_s, 0.1, 1e5);
  c.range("link_time_base_s", o.link_time_base_s, 1.0, 1e5);
  c.range("link_time_per_m_s", o.link_time_per_m_s, 0.0, 1e4);
  c.range("no_progress_s", o.no_progress_s, 1.0, 1e5);
  c.range("progress_m", o.progress_m, 0.01, 10.0);
  c.range("lost_rejections", o.lost_rejections, 1, 1000);
  c.range("prior_sigma_m", o.prior_sigma_m, 0.01, 10.0);
  c.range("short_move_m", o.short_move_m, 0.05, 5.0);
  c.range("short_moves", o.short_moves, 0, 20);
  c.range("relocalize_attempts", o.relocalize_attempts, 1, 20);
  c.range("max_replans", o.max_replans, 0, 1000);
  c.range("room_switch_fraction", o.room_switch_fraction, 0.0, 1.0);
  c.range("trust_travel_m", o.trust_travel_m, 0.0, 1e3);
}

namespace {
using recognition::RecognitionStatus;
bool recognized(const recognition::RecognitionResult& r) {
  return r.status == RecognitionStatus::kRecognized && r.place.valid();
}
}  // namespace

// ---- commands

void Controller::on(const Command& c, const NavigateTo& m, hal::CommandFrame&) {
  if (snap_.activity != Activity::kIdle) return reject(c, RejectReason::kBusy);
  if (m.place.truncated()) return reject(c, RejectReason::kNameTooLong);
  const PlaceId goal = map_.find_place(m.place.view());
  if (!goal.valid()) return reject(c, RejectReason::kUnknownPlace);
  if (map_.link_count() == 0) return reject(c, RejectReason::kNoNetwork);
  if (navigating()) nav_finish(NavOutcome::kCancelled);
  motion_.stop();
  const int rejections = nav_.rejections_in_row;
  nav_ = NavState{};
  nav_.rejections_in_row = rejections;
  nav_.command_id = c.id;
  nav_.goal = goal;
  emit(c.id, Severity::kInfo, NavigationStarted{goal});
  // Paper 3: the robot starts at an unknown place with an unknown heading.
  nav_phase(NavPhase::kRecognizingStart);
  nav_recognize(false);
}

void Controller::on(const Command& c, const CancelNavigation&, hal::CommandFrame&) {
  if (!navigating()) return;
  nav_.command_id = c.id != 0 ? c.id : nav_.command_id;
  sweep_.cancel();
  snap_.activity = Activity::kIdle;
  nav_finish(NavOutcome::kCancelled);
}

void Controller::on(const Command& c, const RecognizeNow&, hal::CommandFrame&) {
  if (navigating()) {
    if (snap_.activity != Activity::kIdle) return reject(c, RejectReason::kBusy);
    nav_lost(LostReason::kOperator);
    return;
  }
  if (sweeping_or_driving()) return reject(c, RejectReason::kBusy);
  start_sweep(SweepPurpose::kRecognition, RoomId{}, {c.id, Recognize{false, 0.0, true, false, 0.5, Stretch{}}});
}

// ---- the state machine

void Controller::nav_phase(NavPhase p) {
  if (nav_.phase == p) return;
  nav_.phase = p;
  emit(nav_.command_id, Severity::kInfo, PhaseChanged{p});
}

void Controller::nav_recognize(bool with_prior) {
  nav_.awaiting = true;
  nav_.with_prior = with_prior && snap_.active_room.valid();
  recognition_finished_ = false;
  const Command rc{nav_.command_id,
                   Recognize{false, 0.0, false, nav_.with_prior, opt_.executive.prior_sigma_m, Stretch{}}};
  start_sweep(SweepPurpose::kRecognition, RoomId{}, rc);
}

void Controller::step_navigation(const hal::SensorFrame& frame, hal::CommandFrame& out, motion::Velocities* v) {
  if (nav_.awaiting) {
    if (recognition_finished_) nav_recognition_done(out);
    return;
  }
  if (nav_.phase == NavPhase::kTraversing || nav_.phase == NavPhase::kReturning ||
      nav_.phase == NavPhase::kShortMove || nav_.phase == NavPhase::kApproaching)
    nav_drive(frame, out, v);
}

void Controller::nav_recognition_done(hal::CommandFrame& out) {
  nav_.awaiting = false;
  recognition_finished_ = false;
  const recognition::RecognitionResult r = snap_.last_recognition;
  switch (nav_.phase) {
    case NavPhase::kRecognizingStart: return nav_start_result(r, out);
    case NavPhase::kConfirming: return nav_confirm_result(r, out);
    case NavPhase::kRelocalizing: return nav_relocalize_result(r, out);
    default: return;
  }
}

void Controller::nav_adopt(PlaceId place, RoomId room, const hal::Pose2& pose_in_room, hal::CommandFrame& out,
                           bool global, bool resolved, PlaceId settles_start) {
  // The sweep began where the robot still stands: the answer is the pose now.
  const hal::Pose2 pose = answer_now(pose_in_room);
  const bool room_changed = snap_.active_room != room;
  snap_.active_room = room;
  report_definition(define_pose(pose, out), nav_.command_id, PoseSource::kRecognition);
  if (room_changed) emit(nav_.command_id, Severity::kInfo, RoomChanged{room});
  nav_.current = place;
  nav_.rejections_in_row = 0;
  Localized l;
  l.place = place, l.global = global, l.resolved = resolved, l.hypothesis = nav_.hypothesis;
  l.start = settles_start;
  emit(nav_.command_id, Severity::kInfo, l);
}

void Controller::nav_start_result(const recognition::RecognitionResult& r, hal::CommandFrame& out) {
  if (recognized(r)) {
    // After a short move the start is the place recognized from a step away -- whether the
    // answer before it was ambiguous (candidates kept) or unknown (someone in the sweep).
    const bool moved = nav_.candidate_count > 0 || nav_.attempts > 0;
    nav_adopt(r.place, r.room, r.pose_in_room, out, true, moved, moved ? r.place : PlaceId{});
    return nav_plan();
  }
  recognition::Candidate found;
  if (r.status == RecognitionStatus::kAmbiguous && nav_resolve(r, &found)) {
    nav_adopt(found.place, found.room, found.pose_in_room, out, true, true, found.place);
    return nav_plan();
  }
  const bool look_alike = r.status == RecognitionStatus::kAmbiguous &&
                          r.ambiguity == recognition::Ambiguity::kLookAlike && r.candidate_count > 0;
  if (look_alike || nav_.attempts >= opt_.executive.short_moves) {
    if (r.status != RecognitionStatus::kAmbiguous || r.candidate_count == 0) return nav_finish(NavOutcome::kNotRecognized);
    // Context: drive the first link from the best candidate and recognize its arrival globally;
    // every candidate is kept, each predicting where the arrival will be.
    const recognition::Candidate& best = r.candidates[0];
    nav_hypothesis_from(r.candidates.data(), r.candidate_count, 0);
    nav_adopt(best.place, best.room, best.pose_in_room, out, true, false);
    return nav_plan();
  }
  // Never a guess: move a little and look again, keeping the candidates for the next answer.
  nav_keep_candidates(r.candidates.data(), r.status == RecognitionStatus::kAmbiguous ? r.candidate_count : 0);
  nav_.candidates_at = sweep_frame_;
  nav_short_move(NavPhase::kRecognizingStart);
}

void Controller::nav_confirm_result(const recognition::RecognitionResult& r, hal::CommandFrame& out) {
  if (nav_.approaching) {
    // At the goal's centre after being recognized there away from a link's arrival: this
    // recognition, with the pose prior and agreeing with odometry, is the arrival -- when it
    // pins the pose to the goal's search window. The approach followed an answer that may
    // have slid (matched beyond the window, along a corridor), and its prior is that answer.
    nav_.approaching = false;
    const recognition::PoseUncertainty& u = r.uncertainty;
    const bool pinned = !u.valid || u.major_m <= opt_.recognition_window_m();
    if (recognized(r) && r.place == nav_.goal && pinned && nav_agrees_with_odometry(r)) {
      nav_adopt(r.place, r.room, r.pose_in_room, out, false, r.resolved_by_prior);
      return nav_finish(NavOutcome::kArrived);
    }
    return nav_lost(LostReason::kDisagreement);
  }
  PlaceId start;  // the start place a hypothesis' recognized arrival settles
  if (nav_.hypothesis) {
    // The start was a hypothesis: a recognized arrival settles it; the link learns nothing.
    nav_.hypothesis = false;
    Candidates consistent{};
    Origins origins{};
    const int n = !recognized(r) && r.status == RecognitionStatus::kAmbiguous
                      ? nav_resolve_hypothesis(r.candidates.data(), r.candidate_count, consistent, &origins)
                      : 0;
    if (n == 1) {
      // One arrival candidate agrees with where one start candidate and the travel since put
      // the robot: both are settled.
      const recognition::Candidate found = consistent[0];
      nav_.candidate_count = 0;
      if (found.place != nav_.target) nav_link_failed(LinkFailure::kWrongPlace, false);
      nav_adopt(found.place, found.room, found.pose_in_room, out, true, true, origins[0]);
      if (found.place == nav_.target) ++nav_.links_done;
      return nav_plan();
    }
    if (n > 1) {
      // Several agree (look-alike rooms on look-alike corridors): the hypotheses go on as these
      // candidates, the one the hypothesis predicted (the target) first when it is among them,
      // to be told apart at the next arrival. Never settled at the goal by a guess.
      int best = 0;
      for (int i = 0; i < n; ++i)
        if (consistent[static_cast<std::size_t>(i)].place == nav_.target) best = i;
      const recognition::Candidate b = consistent[static_cast<std::size_t>(best)];
      if (b.place == nav_.goal) {
        nav_.candidate_count = 0;
        return nav_finish(NavOutcome::kNotRecognized);
      }
      nav_hypothesis_from(consistent.data(), n, best, &origins);
      nav_adopt(b.place, b.room, b.pose_in_room, out, true, false);
      return nav_plan();
    }
    // A recognized arrival settles the start it is consistent with.
    if (recognized(r)) start = nav_settled_start(r);
    nav_.candidate_count = 0;
    if (recognized(r) && r.place != nav_.target) {
      nav_link_failed(LinkFailure::kWrongPlace, false);
      nav_adopt(r.place, r.room, r.pose_in_room, out, true, true, start);
      return nav_plan();
    }
    if (!recognized(r)) {
      nav_link_failed(LinkFailure::kNotConfirmed, false);
      return nav_lost(LostReason::kDisagreement);
    }
    // The hypothesis was right: its arrival, below, settles the start.
  }
  if (recognized(r) && r.place == nav_.target && nav_agrees_with_odometry(r)) {
    const int n = network_.record(map_, nav_.link, true, snap_.timestamp_us, changes_.data(),
                                  static_cast<int>(changes_.size()));
    emit(nav_.command_id, Severity::kInfo,
         LinkTraversed{nav_.link, true, LinkFailure::kTimedOut, odometry_.state().distance_m - nav_.leg_start_distance_m,
                       static_cast<double>(snap_.timestamp_us - nav_.leg_started_us) * 1e-6});
    nav_learn(n);
    ++nav_.links_done;
    nav_adopt(r.place, r.room, r.pose_in_room, out, !nav_.with_prior, r.resolved_by_prior, start);
    if (nav_.current == nav_.goal) {
      // Odometry halted the robot at the goal, but the answer puts it beyond the goal's search
      // window from the centre (odometry was off by as much): not an arrival yet -- to the
      // centre by the answer's pose, and confirm there (Stanford seed 9 "arrived" 0.88 m from
      // lab_east, which its answer said).
      if (r.pose_in_place.translation().norm() > opt_.recognition_window_m()) return nav_approach();
      return nav_finish(NavOutcome::kArrived);
    }
    ++nav_.route_index;
    if (nav_.route_index >= nav_.route.count) return nav_plan();
    return nav_start_link();
  }
  // The robot is not where it thinks: the link failed, and it is lost until recognized.
  nav_link_failed(recognized(r) && r.place != nav_.target ? LinkFailure::kWrongPlace : LinkFailure::kNotConfirmed, true);
  nav_lost(LostReason::kDisagreement);
}

void Controller::nav_relocalize_result(const recognition::RecognitionResult& r, hal::CommandFrame& out) {
  if (recognized(r) && nav_agrees_with_odometry(r)) {
    nav_adopt(r.place, r.room, r.pose_in_room, out, !nav_.with_prior, r.resolved_by_prior);
    return nav_plan();
  }
  if (nav_.with_prior && nav_pose_trusted()) return nav_by_odometry();
  if (nav_.with_prior) return nav_recognize(false);  // without the prior: wherever it is
  // Recognized globally and still not placed: the robot is as at a start it knows nothing
  // of. Look-alike places are told apart as there -- by a short move, or by driving the first
  // link from the best candidate and recognizing its arrival -- never by a guess.
  if (r.status == RecognitionStatus::kAmbiguous && r.candidate_count > 0) return nav_start_result(r, out);
  if (++nav_.attempts > opt_.executive.relocalize_attempts) return nav_finish(NavOutcome::kNotRecognized);
  nav_short_move(NavPhase::kRelocalizing);
}

void Controller::nav_learn(int count) {
  for (int i = 0; i < count; ++i) {
    const navigation::LinkChange& ch = changes_[static_cast<std::size_t>(i)];
    const map::Link& l = map_.link(ch.link);
    emit(nav_.command_id, Severity::kInfo, LinkConfidenceChanged{ch.link, l.from, l.to, ch.before, ch.after, ch.reason});
  }
}

void Controller::nav_plan() {
  nav_learn(network_.recover(map_, snap_.timestamp_us, changes_.data(), static_cast<int>(changes_.size())));
  // Recognized at the goal by a start, a re-localization or a settled hypothesis -- wherever
  // within the search window, or beyond it by a match that slid -- is not yet an arrival: to
  // the centre, and confirm there as at the end of a link.
  if (nav_.current == nav_.goal) return nav_approach();
  if (nav_.replans > opt_.executive.max_replans) return nav_finish(NavOutcome::kGaveUp);
  if (!network_.plan(map_, nav_.current, nav_.goal, &nav_.route)) return nav_finish(NavOutcome::kNoRoute);
  emit(nav_.command_id, Severity::kInfo, RoutePlanned{nav_.current, nav_.goal, nav_.route, nav_.replans});
  ++nav_.replans;
  nav_.route_index = 0;
  nav_start_link();
}

std::optional<hal::Vec2> Controller::place_in_active(PlaceId p) const {
  const map::Place& pl = map_.place(p);
  const auto t = map_.transform_between(pl.room, snap_.active_room);
  if (!t) return std::nullopt;
  return t->apply(pl.pose_in_room.translation());
}

void Controller::nav_start_leg(NavPhase phase, hal::Vec2 to, double limit_s) {
  nav_.from = odometry_.state().pose.translation();
  nav_.to = to;
  nav_.leg_started_us = snap_.timestamp_us;
  nav_.leg_limit_s = limit_s;
  nav_.leg_start_distance_m = odometry_.state().distance_m;
  nav_.progress.restart((to - nav_.from).norm(), snap_.timestamp_us);
  nav_.near = nav_.progress;
  driver_.reset();
  nav_phase(phase);
}

double Controller::nav_leg_limit_s(hal::Vec2 to) const {
  return opt_.executive.link_time_base_s +
         opt_.executive.link_time_per_m_s * (to - odometry_.state().pose.translation()).norm();
}

void Controller::nav_approach() {
  const auto to = place_in_active(nav_.goal);
  if (!to || ++nav_.approaches > opt_.executive.relocalize_attempts) return nav_finish(NavOutcome::kNotRecognized);
  nav_.target = nav_.goal;
  nav_.target_room = map_.place(nav_.goal).room;
  nav_start_leg(NavPhase::kApproaching, *to, nav_leg_limit_s(*to));
}

void Controller::nav_start_link() {
  nav_.link = nav_.route.links[nav_.route_index];
  const map::Link& l = map_.link(nav_.link);
  nav_.target = l.to;
  nav_.target_room = map_.place(l.to).room;
  const auto to = place_in_active(l.to);
  if (!to) return nav_finish(NavOutcome::kNoRoute);  // no transform into the target's room
  nav_.switch_pending = nav_.target_room != snap_.active_room;
  const double limit = nav_leg_limit_s(*to);
  emit(nav_.command_id, Severity::kInfo, LinkStarted{nav_.link, l.confidence, limit});
  nav_start_leg(NavPhase::kTraversing, *to, limit);
}

void Controller::nav_short_move(NavPhase after) {
  // Towards the most open of eight directions, a short way (within the recognition window).
  const hal::Pose2 p = odometry_.state().pose;
  double best = -1.0;
  hal::Vec2 to = p.translation();
  for (int k = 0; k < 8; ++k) {
    const double a = p.theta + k * hal::kPi / 4.0;
    const hal::Vec2 q{p.x + 2.0 * opt_.executive.short_move_m * std::cos(a), p.y + 2.0 * opt_.executive.short_move_m * std::sin(a)};
    const double room = driver_.memory().nearest(q);
    if (room > best + 1e-9) best = room, to = {p.x + opt_.executive.short_move_m * std::cos(a), p.y + opt_.executive.short_move_m * std::sin(a)};
  }
  ++nav_.attempts;
  nav_.after_move = after;
  nav_start_leg(NavPhase::kShortMove, to, 30.0);
}

void Controller::nav_lost(LostReason why) {
  emit(nav_.command_id, Severity::kWarning, LostDetected{why});
  nav_.registered = false;  // odometry means nothing until a registration is accepted again
  nav_.hypothesis = false;
  nav_.candidate_count = 0;
  nav_.current = PlaceId{};
  nav_.attempts = 0;
  nav_phase(NavPhase::kRelocalizing);
  nav_recognize(false);
}

void Controller::nav_link_failed(LinkFailure why, bool penalize) {
  ++nav_.failures;
  emit(nav_.command_id, Severity::kWarning,
       LinkTraversed{nav_.link, false, why, odometry_.state().distance_m - nav_.leg_start_distance_m,
                     static_cast<double>(snap_.timestamp_us - nav_.leg_started_us) * 1e-6});
  if (penalize)
    nav_learn(network_.record(map_, nav_.link, false, snap_.timestamp_us, changes_.data(),
                              static_cast<int>(changes_.size())));
}

void Controller::nav_switch_room(hal::CommandFrame& out) {
  const auto t = map_.transform_between(snap_.active_room, nav_.target_room);
  nav_.switch_pending = false;
  if (!t) return;
  const hal::Pose2 before = odometry_.state().pose;
  snap_.active_room = nav_.target_room;
  report_definition(define_pose(*t * before, out), nav_.command_id, PoseSource::kRoomChange);
  nav_.from = t->apply(nav_.from);
  nav_.to = t->apply(nav_.to);
  emit(nav_.command_id, Severity::kInfo, RoomChanged{nav_.target_room});
}

void Controller::nav_drive(const hal::SensorFrame& frame, hal::CommandFrame& out, motion::Velocities* v) {
  const motion::OdometryState& o = odometry_.state();
  const double remaining = (nav_.to - o.pose.translation()).norm();
  const ExecutiveOptions& eo = opt_.executive;
  const std::uint64_t now = snap_.timestamp_us;
  nav_.progress.update(remaining, eo.progress_m, now);
  const bool near = remaining <= eo.near_m;
  if (near) nav_.near.update(remaining, eo.near_progress_m, now);
  else nav_.near.restart(remaining, now);
  const double elapsed = static_cast<double>(snap_.timestamp_us - nav_.leg_started_us) * 1e-6;
  if (remaining <= eo.arrive_m) return nav_leg_done(true, LinkFailure::kTimedOut, out);
  if (nav_.phase == NavPhase::kTraversing && nav_.rejections_in_row >= eo.lost_rejections) {
    nav_link_failed(LinkFailure::kLost, false);  // being lost is not the link's fault
    return nav_lost(LostReason::kRegistrations);
  }
  if (near && nav_.near.stalled_s(now) > eo.near_stall_s)
    return nav_leg_done(true, LinkFailure::kTimedOut, out);
  if (elapsed > nav_.leg_limit_s) return nav_leg_done(near, LinkFailure::kTimedOut, out);
  if (nav_.progress.stalled_s(now) > eo.no_progress_s)
    return nav_leg_done(near, LinkFailure::kNoProgress, out);
  if (nav_.switch_pending) {
    const hal::Vec2 d = nav_.to - nav_.from;
    const hal::Vec2 r = o.pose.translation() - nav_.from;
    const double len2 = d.x * d.x + d.y * d.y;
    if (len2 > 0 && (r.x * d.x + r.y * d.y) / len2 >= opt_.executive.room_switch_fraction && !out.define_position)
      nav_switch_room(out);
  }
  navigation::DriveContext ctx;
  ctx.pose = odometry_.state().pose;
  ctx.now_us = snap_.timestamp_us;
  ctx.bumpers = frame.bumpers;
  ctx.bumper_segments = robot_.base.bumper_segments;
  ctx.radius_m = robot_.base.radius_m;
  ctx.room_grid = snap_.active_room.valid() && map_.room(snap_.active_room).mapped ? &map_.room(snap_.active_room).grid : nullptr;
  ctx.from = nav_.from;
  ctx.goal = nav_.to;
  snap_.drive = driver_.drive(ctx);
  v->translation_mps = snap_.drive.decision.translation_mps;
  v->steering_radps = std::clamp(snap_.drive.decision.steering_radps, -robot_.base.max_steering_radps,
                                 robot_.base.max_steering_radps);
}

void Controller::nav_leg_done(bool arrived, LinkFailure why, hal::CommandFrame& out) {
  (void)out;
  snap_.drive = {};
  switch (nav_.phase) {
    case NavPhase::kTraversing:
      if (arrived) {
        nav_phase(NavPhase::kConfirming);
        return nav_recognize(!nav_.hypothesis);
      }
      nav_link_failed(why, !nav_.hypothesis);
      nav_.hypothesis = false;  // where the robot is will be recognized on the way back
      nav_.candidate_count = 0;
      {
        // Back to the nearer place of the link, by odometry, to recognize there.
        const map::Link& l = map_.link(nav_.link);
        const auto a = place_in_active(l.from), b = place_in_active(l.to);
        const hal::Vec2 here = odometry_.state().pose.translation();
        const hal::Vec2 back = !b || (a && (*a - here).norm() <= (*b - here).norm()) ? (a ? *a : here) : *b;
        return nav_start_leg(NavPhase::kReturning, back, nav_leg_limit_s(back));
      }
    case NavPhase::kReturning:
      nav_phase(NavPhase::kRelocalizing);
      return nav_recognize(true);
    case NavPhase::kShortMove:
      nav_phase(nav_.after_move);
      return nav_recognize(false);
    case NavPhase::kApproaching:
      // Kept from the centre (someone walking up and down in front) with a registered pose:
      // another approach, not a sweep off the place. Else the robot recognizes where it
      // stopped, with the prior; only an answer at the goal agreeing with odometry ends the trip.
      if (!arrived && nav_pose_trusted()) return nav_approach();
      nav_phase(NavPhase::kConfirming);
      nav_.approaching = true;
      return nav_recognize(true);
    default: return;
  }
}

void Controller::nav_finish(NavOutcome outcome) {
  snap_.drive = {};
  emit(nav_.command_id, outcome == NavOutcome::kArrived ? Severity::kInfo : Severity::kWarning,
       NavigationFinished{nav_.goal, outcome, nav_.links_done, nav_.failures, nav_.replans});
  nav_.awaiting = false;
  nav_phase(NavPhase::kIdle);
}

}  // namespace magellan::controller::core
