#include "host/sim/recognition_trials.hpp"

#include <cmath>
#include <optional>
#include <stdexcept>

#include "controller/base/units.hpp"
#include "hal/rng.hpp"
#include "hal/sim/world_geometry.hpp"
#include "host/sim/teaching.hpp"

namespace magellan::host::sim {

namespace command = controller::core::command;
using controller::core::Event;
using controller::core::Recognized;
using controller::recognition::RecognitionStatus;

const char* to_string(Outcome o) {
  switch (o) {
    case Outcome::kCorrect: return "correct";
    case Outcome::kPoseOff: return "pose_off";
    case Outcome::kWrongPlace: return "wrong_place";
    case Outcome::kAmbiguousWithTruth: return "ambiguous_with_truth";
    case Outcome::kAmbiguousWithoutTruth: return "ambiguous_without_truth";
    case Outcome::kUnknown: return "unknown";
    case Outcome::kSweepFailed: return "sweep_failed";
    case Outcome::kNoPlaces: return "no_places";
  }
  return "?";
}

namespace {
Outcome judge(const Trial& t) {
  const bool close = t.trans_err_m <= controller::base::inches(6) && t.rot_err_deg <= 3.0;
  switch (t.status) {
    case RecognitionStatus::kRecognized:
      return !t.right_place ? Outcome::kWrongPlace : close ? Outcome::kCorrect : Outcome::kPoseOff;
    case RecognitionStatus::kAmbiguous:
      for (const std::string& c : t.candidates)
        if (c == t.place) return Outcome::kAmbiguousWithTruth;
      return Outcome::kAmbiguousWithoutTruth;
    case RecognitionStatus::kUnknown: return Outcome::kUnknown;
    case RecognitionStatus::kNoPlaces: return Outcome::kNoPlaces;
  }
  return Outcome::kNoPlaces;
}
}  // namespace

hal::Pose2 trial_pose(const hal::sim::World& w, const hal::sim::Place& p, double offset, bool global,
                      hal::Rng& rng) {
  const auto solids = hal::sim::solid_segments(w, hal::sim::arranged_furniture(w, nullptr));
  const hal::sim::Room* room = w.find_room(p.room);
  for (int attempt = 0; attempt < 1000; ++attempt) {
    const double r = offset * std::sqrt(rng.uniform());
    const double a = rng.uniform(-hal::kPi, hal::kPi);
    const hal::Vec2 c = p.pose.translation() + hal::unit(a) * r;
    if (hal::sim::clearance(solids, c) < hal::sim::kSpotClearance_m || !room->contains(c)) continue;
    const double heading = global ? rng.uniform(-hal::kPi, hal::kPi)
                                  : p.pose.theta + hal::deg_to_rad(rng.uniform(-5.0, 5.0));
    return {c.x, c.y, hal::wrap_angle(heading)};
  }
  return p.pose;
}

namespace {

// Sweeps and recognizes where the robot stands; returns the Recognized event, or nothing when
// the sweep failed.
std::optional<Recognized> recognize_here(RunLoop& loop, const TrialOptions& o, int trial, double* match_seconds) {
  controller::core::Controller& ctl = loop.controller();
  // Paper mode: the heading is known to +-5 deg, so the place grids (taught at the place's
  // heading) are expected unrotated.
  const auto id = static_cast<std::uint32_t>(trial);
  ctl.submit(o.pose_prior ? command::recognize_with_pose_prior(o.prior_sigma_m, false, id)
             : o.global   ? command::recognize(false, id)
                          : command::recognize_with_heading(0.0, false, id));
  bool done = false;
  std::optional<Recognized> result;
  bool recognizing = false;
  loop.run_until(
      [&] {
        if (recognizing) *match_seconds += loop.last_tick_seconds();
        recognizing = ctl.snapshot().activity == controller::core::Activity::kRecognizing;
        return done;
      },
      20000, [&](const Event& e) {
        if (o.failsafes) o.failsafes->record(e);
        if (const auto* r = e.get<Recognized>()) {
          result = *r;
          done = true;
        }
        if (e.type() == controller::core::EventType::kSweepFailed && e.command_id == id) done = true;
      });
  if (!done) throw std::runtime_error("recognition did not finish in trial " + std::to_string(trial));
  return result;
}

}  // namespace

std::vector<Trial> run_trials(hal::sim::Simulator& sim, RunLoop& loop, const TrialOptions& o,
                              const std::function<void(int)>& progress) {
  const hal::sim::World& world = sim.world();
  const controller::core::Controller& ctl = loop.controller();
  hal::Rng rng(o.seed ^ 0x5EC0A11EDull);
  hal::Rng odometry(o.seed ^ 0x0D0E7E4ull);  // the priors' errors, apart from the trial poses
  std::vector<Trial> trials;
  for (int i = 0; i < o.trials; ++i) {
    const hal::sim::Place& place = world.places[rng.below(world.places.size())];
    put_down(sim, trial_pose(world, place, o.offset_m, o.global, rng));
    if (o.pose_prior) {
      const hal::Pose2 truth = to_room_frame(world, place.room, sim.truth().pose);
      const hal::Pose2 prior{truth.x + odometry.normal(0.0, o.prior_error_m), truth.y + odometry.normal(0.0, o.prior_error_m),
                             hal::wrap_angle(truth.theta + hal::deg_to_rad(odometry.normal(0.0, o.prior_error_deg)))};
      loop.controller().submit(command::set_pose(prior, place.room));
    }
    Trial t;
    double match_seconds = 0.0;
    const std::optional<Recognized> answer = recognize_here(loop, o, i + 1, &match_seconds);
    if (!answer) {
      t.outcome = Outcome::kSweepFailed;
      t.place = place.name;
      t.truth = to_room_frame(world, place.room, sim.truth().pose);
      trials.push_back(t);
      if (progress) progress(i + 1);
      continue;
    }
    const Recognized& r = *answer;
    t.match_ms = match_seconds * 1e3;
    t.sweep_s = ctl.snapshot().sweep_ticks * ctl.robot().period_s();
    t.evaluations = static_cast<double>(ctl.snapshot().last_recognition.evaluations);
    t.status = r.result.status;
    // By name: a map loaded from the database lists its places in another order.
    const hal::sim::Place* got = r.result.place.valid() ? world.find_place(r.place_name.view()) : nullptr;
    t.right_place = got && got->name == place.name;
    t.place = place.name;
    t.truth = to_room_frame(world, place.room, sim.truth().pose);
    t.score = r.result.score;
    t.margin = r.result.margin;
    t.result = r.result;
    for (int k = 0; k < r.result.candidate_count; ++k)
      t.candidates.emplace_back(ctl.map().place(r.result.candidates[static_cast<std::size_t>(k)].place).name.view());
    if (r.result.place.valid() && ctl.map().place(r.result.place).similar_count > 0) {
      const auto& s = ctl.map().place(r.result.place).similar[0];
      t.closest = ctl.map().place(s.other).name.view();
      t.deficit_closest = s.self_score - s.score;
    }
    if (r.result.candidate_count >= 2) {
      const controller::map::PlaceId b = r.result.candidates[0].place, c = r.result.candidates[1].place;
      if (const auto* s = ctl.map().place(b).similarity_to(c)) {
        t.distinct_best_runner = s->distinctness();
        t.deficit_best_runner = s->self_score - s->score;
      }
      if (const auto* s = ctl.map().place(c).similarity_to(b)) t.distinct_runner_best = s->distinctness();
    }
    if (got) {
      t.answer = got->name;
      t.estimate = r.pose;
      const hal::Pose2 truth_room = to_room_frame(world, got->room, sim.truth().pose);
      t.trans_err_m = std::hypot(r.pose.x - truth_room.x, r.pose.y - truth_room.y);
      t.rot_err_deg = std::abs(hal::rad_to_deg(hal::wrap_angle(r.pose.theta - truth_room.theta)));
      const controller::recognition::PoseUncertainty& u = r.result.uncertainty;
      const hal::Vec2 e{r.pose.x - truth_room.x, r.pose.y - truth_room.y};
      const hal::Vec2 axis = hal::unit(u.major_direction_rad);
      t.err_along_m = e.x * axis.x + e.y * axis.y;
      t.err_across_m = -e.x * axis.y + e.y * axis.x;
      t.along_covered = u.valid && std::abs(t.err_along_m) <= u.major_m;
      t.uncertainty_covers = u.valid && std::abs(t.err_along_m) <= u.major_m && std::abs(t.err_across_m) <= std::max(u.minor_m, 1e-9) &&
                             hal::deg_to_rad(t.rot_err_deg) <= u.theta_rad;
    }
    t.outcome = judge(t);
    t.correct = t.outcome == Outcome::kCorrect;
    trials.push_back(t);
    if (progress) progress(i + 1);
  }
  return trials;
}

}  // namespace magellan::host::sim
