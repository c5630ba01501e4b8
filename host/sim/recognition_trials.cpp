#include "host/sim/recognition_trials.hpp"

#include <cmath>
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

// Sweeps and recognizes where the robot stands; returns the Recognized event.
Recognized recognize_here(RunLoop& loop, bool global, int trial, double* match_seconds) {
  controller::core::Controller& ctl = loop.controller();
  // Paper mode: the heading is known to +-5 deg, so the place grids (taught at the place's
  // heading) are expected unrotated.
  const auto id = static_cast<std::uint32_t>(trial);
  ctl.submit(global ? command::recognize(false, id) : command::recognize_with_heading(0.0, false, id));
  bool done = false;
  Recognized result;
  bool recognizing = false;
  loop.run_until(
      [&] {
        if (recognizing) *match_seconds += loop.last_tick_seconds();
        recognizing = ctl.snapshot().activity == controller::core::Activity::kRecognizing;
        return done;
      },
      20000, [&](const Event& e) {
        if (const auto* r = e.get<Recognized>()) {
          result = *r;
          done = true;
        }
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
  std::vector<Trial> trials;
  for (int i = 0; i < o.trials; ++i) {
    const hal::sim::Place& place = world.places[rng.below(world.places.size())];
    put_down(sim, trial_pose(world, place, o.offset_m, o.global, rng));
    Trial t;
    double match_seconds = 0.0;
    const Recognized r = recognize_here(loop, o.global, i + 1, &match_seconds);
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
    if (got) {
      t.answer = got->name;
      t.estimate = r.pose;
      const hal::Pose2 truth_room = to_room_frame(world, got->room, sim.truth().pose);
      t.trans_err_m = std::hypot(r.pose.x - truth_room.x, r.pose.y - truth_room.y);
      t.rot_err_deg = std::abs(hal::rad_to_deg(hal::wrap_angle(r.pose.theta - truth_room.theta)));
    }
    t.correct = t.right_place && t.status == RecognitionStatus::kRecognized &&
                t.trans_err_m <= controller::base::inches(6) && t.rot_err_deg <= 3.0;
    trials.push_back(t);
    if (progress) progress(i + 1);
  }
  return trials;
}

}  // namespace magellan::host::sim
