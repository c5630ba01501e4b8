// Where the navigation executive believes the robot is, beyond what one recognition says:
// the candidates of an ambiguous answer told apart by the travel since an earlier one (a short
// move, a hypothesis start and its arrival), answers sought with the pose prior checked
// against odometry, and the registered pose trusted over a re-localization that contradicts
// it (docs/navigation.md). The state machine that asks is controller_navigation.cpp.
#include <cmath>

#include "controller/core/controller.hpp"

namespace magellan::controller::core {

namespace {
// Two headings of the robot (a prediction and an answer, odometry and an answer) that are
// this close are the same pose's.
constexpr double kReachRad = 0.3;
}  // namespace

bool Controller::nav_agrees_with_odometry(const recognition::RecognitionResult& r) const {
  // A sweep taken beyond a place's search window (a return that did not get there) can still
  // match it, at a pose the robot is not at: an answer sought with the pose prior must put the
  // robot where odometry does, within three of the prior's sigmas and kReachRad of heading.
  // Without the prior (a kidnapped robot's odometry means nothing) there is nothing to check.
  if (!nav_.with_prior) return true;
  const auto t = map_.transform_between(r.room, snap_.active_room);
  if (!t) return false;
  const hal::Pose2 odo = odometry_.state().pose;
  const hal::Pose2 now = *t * answer_now(r.pose_in_room);
  return (now.translation() - odo.translation()).norm() <= 3.0 * opt_.executive.prior_sigma_m &&
         std::abs(hal::wrap_angle(now.theta - odo.theta)) <= kReachRad;
}

bool Controller::nav_pose_trusted() const {
  return nav_.registered && nav_.rejections_in_row == 0 &&
         odometry_.state().distance_m - nav_.registered_at_m <= opt_.executive.trust_travel_m;
}

void Controller::nav_by_odometry() {
  // The nearest place to the registered pose (in the active room's frame).
  const hal::Vec2 here = odometry_.state().pose.translation();
  PlaceId best;
  double best_d = 0.0;
  for (const PlaceId p : map::places(map_)) {
    const auto at = place_in_active(p);
    if (!at) continue;
    const double d = (*at - here).norm();
    if (!best.valid() || d < best_d) best = p, best_d = d;
  }
  if (!best.valid()) return nav_recognize(false);
  nav_.current = best;
  Localized l;
  l.place = best, l.global = false, l.by_odometry = true;
  emit(nav_.command_id, Severity::kInfo, l);
  nav_plan();
}

int Controller::nav_consistent(const recognition::Candidate* candidates, int count, const hal::Pose2& motion,
                               double reach_m, bool across_rooms, Candidates& out, Origins* origins) const {
  // Each kept candidate, moved by the robot's travel since, predicts where the robot is now.
  int n = 0;
  for (int j = 0; j < count; ++j) {
    const recognition::Candidate& c = candidates[j];
    bool agrees = false;
    PlaceId origin;
    for (int i = 0; i < nav_.candidate_count; ++i) {
      const recognition::Candidate& e = nav_.candidates[static_cast<std::size_t>(i)];
      hal::Pose2 seen = c.pose_in_room;
      if (across_rooms) {
        const auto c_in_e = map_.transform_between(c.room, e.room);
        if (!c_in_e) continue;
        seen = *c_in_e * c.pose_in_room;
      } else if (e.room != c.room) {
        continue;
      }
      const hal::Pose2 predicted = e.pose_in_room * motion;
      if ((predicted.translation() - seen.translation()).norm() < reach_m &&
          std::abs(hal::wrap_angle(predicted.theta - seen.theta)) < kReachRad) {
        // Kept candidates of different start places that both predict it: no one start.
        const PlaceId o = nav_.origins[static_cast<std::size_t>(i)];
        origin = !agrees || origin == o ? o : PlaceId{};
        agrees = true;
      }
    }
    if (!agrees) continue;
    if (origins) (*origins)[static_cast<std::size_t>(n)] = origin;
    out[static_cast<std::size_t>(n++)] = c;
  }
  return n;
}

bool Controller::nav_resolve(const recognition::RecognitionResult& r, recognition::Candidate* found) const {
  // The candidates of the sweep before the short move, moved by odometry since (same room
  // only): exactly one new candidate consistent with some prediction settles it.
  if (nav_.candidate_count == 0) return false;
  Candidates consistent{};
  if (nav_consistent(r.candidates.data(), r.candidate_count, nav_.candidates_at.inverse() * sweep_frame_, 0.4, false,
                     consistent) != 1)
    return false;
  *found = consistent[0];
  return true;
}

int Controller::nav_resolve_hypothesis(const recognition::Candidate* candidates, int count, Candidates& consistent,
                                       Origins* origins) const {
  // The arrival sweep's pose as the hypothesis has it (odometry is in the active room's frame),
  // in the hypothesis' room; the travel since the start sweep is hypothesis^-1 * that.
  if (nav_.candidate_count == 0) return 0;
  const auto to_hypothesis = map_.transform_between(snap_.active_room, nav_.hypothesis_room);
  if (!to_hypothesis) return 0;
  const hal::Pose2 motion = nav_.hypothesis_pose.inverse() * (*to_hypothesis * sweep_frame_);
  return nav_consistent(candidates, count, motion, 3.0 * opt_.executive.prior_sigma_m, true, consistent, origins);
}

PlaceId Controller::nav_settled_start(const recognition::RecognitionResult& r) const {
  recognition::Candidate arrival;
  arrival.place = r.place, arrival.room = r.room, arrival.pose_in_room = r.pose_in_room;
  Candidates consistent{};
  Origins origins{};
  return nav_resolve_hypothesis(&arrival, 1, consistent, &origins) == 1 ? origins[0] : PlaceId{};
}

void Controller::nav_keep_candidates(const recognition::Candidate* candidates, int count, const Origins* origins) {
  nav_.candidate_count = count;
  for (int i = 0; i < count; ++i) {
    const auto k = static_cast<std::size_t>(i);
    nav_.candidates[k] = candidates[i];
    nav_.origins[k] = origins ? (*origins)[k] : candidates[i].place;
  }
}

void Controller::nav_hypothesis_from(const recognition::Candidate* candidates, int count, int best, const Origins* origins) {
  nav_.hypothesis = true;
  nav_.hypothesis_room = candidates[best].room;
  nav_.hypothesis_pose = candidates[best].pose_in_room;
  nav_keep_candidates(candidates, count, origins);
}

}  // namespace magellan::controller::core
