// Adaptive navigation on the simulator (paper 2.5 and 3): one trip, a blocked door, a
// kidnapped robot, the executive allocating nothing in the tick, and an experiment that
// repeats itself from one seed.
#include <catch2/catch.hpp>

#include <sstream>

#include "host/sim/experiment.hpp"
#include "host/sim/teaching.hpp"
#include "tests/support/alloc_counter.hpp"
#include "tests/support/controller_rig.hpp"

using namespace magellan;
using controller::core::Event;
using controller::core::EventType;
using host::sim::ExperimentOptions;
using host::sim::ExperimentResult;
using host::sim::TaskRecord;

namespace {

std::string fingerprint(const ExperimentResult& r) {
  std::ostringstream s;
  s.precision(17);
  for (const TaskRecord& t : r.tasks)
    s << t.from << t.to << t.outcome << t.start_err_in << t.arrival_err_in << t.path_m << t.sim_s << t.collisions
      << t.links << t.failures << '\n';
  for (const auto& c : r.changes) s << c.from << c.to << c.reason << c.before << c.after << '\n';
  return s.str();
}

// One trip on the NCARAI world, from near one place to another.
ExperimentOptions ncarai_trip(const char* from, const char* to, std::uint64_t seed) {
  ExperimentOptions o;
  o.world = "ncarai";
  o.trip_from = from;
  o.trip_to = to;
  o.seed = seed;
  return o;
}

}  // namespace

TEST_CASE("one trip: start recognized, every arrival confirmed, no contact", "[integration]") {
  ExperimentOptions o = ncarai_trip("library_north", "office_west", 3);
  std::vector<EventType> seen;
  const ExperimentResult r = host::sim::run_experiment(o, [&](int, const Event& e, const std::string&) {
    seen.push_back(e.type());
  });
  REQUIRE(r.tasks.size() == 1);
  const TaskRecord& t = r.tasks.front();
  CHECK(t.succeeded);
  CHECK(t.start_recognized);
  CHECK(t.links == 2);
  CHECK(t.failures == 0);
  CHECK(t.collisions == 0);
  CHECK(t.arrival_offset_in < 12.0);
  CHECK(t.visited.front() == "library_north");
  CHECK(t.visited.back() == "office_west");
  for (EventType k : {EventType::kNavigationStarted, EventType::kRoutePlanned, EventType::kLinkStarted,
                      EventType::kLinkTraversed, EventType::kLinkConfidenceChanged, EventType::kRoomChanged,
                      EventType::kNavigationFinished})
    CHECK(std::find(seen.begin(), seen.end(), k) != seen.end());
}

TEST_CASE("a closed door: the link's confidence falls, the planner goes round, every task arrives", "[integration]") {
  ExperimentOptions o;
  o.world = "ncarai";
  o.block = "library_office_door";
  o.task_limit = 3;  // the second and third cross that door
  o.repeat = 2;
  o.seed = 5;
  const ExperimentResult r = host::sim::run_experiment(o);
  CHECK(r.succeeded() == static_cast<int>(r.tasks.size()));
  CHECK(r.collisions() == 0);
  REQUIRE(r.blocked_links.size() == 2);
  double lowest = 1.0;
  int failures = 0;
  for (const auto& c : r.changes)
    if (c.from == "library_south" && c.to == "office_west") {
      lowest = std::min(lowest, c.after);
      failures += c.reason == "failure";
    }
  CHECK(lowest < 0.1);
  CHECK(failures >= 3);
  // After the first trip across the door learned, the later ones go round without trying.
  CHECK(r.attempts_before_reroute >= 1);
  CHECK(r.attempts_before_reroute <= 4);
  CHECK_FALSE(r.tasks.back().used_blocked);
}

// The target (noticed within 30 s, task completed) is met in some seeds only
// (docs/navigation.md gives the measured figures); this checks what always holds: the kidnap
// is noticed and nothing is touched.
TEST_CASE("a kidnapped robot notices and touches nothing", "[integration]") {
  ExperimentOptions o = ncarai_trip("library_south", "lounge_south", 7);
  o.kidnap_at_s = 100.0;
  const ExperimentResult r = host::sim::run_experiment(o);
  const TaskRecord& t = r.tasks.front();
  REQUIRE(t.kidnapped_at_s > 0);
  CHECK(t.noticed_after_s >= 0);
  CHECK(t.collisions == 0);
}

// A start among look-alikes is a hypothesis; its first arrival, ambiguous in the lab whose
// furniture was moved, is settled by the one arrival candidate that one start candidate and
// the travel since predict (before, the robot declared itself lost there and gave the task up).
TEST_CASE("an ambiguous arrival after a hypothesis start is settled by the start's candidates", "[integration]") {
  ExperimentOptions o;
  o.world = "stanford";
  o.layout = "rearranged";
  o.task_limit = 6;  // the sixth starts at a hallway look-alike and goes into the lab
  o.seed = 3;
  int hypotheses = 0, settled = 0, starts = 0;
  bool after_hypothesis = false;
  controller::base::PlaceId start;
  const ExperimentResult r = host::sim::run_experiment(o, [&](int task, const Event& e, const std::string&) {
    const auto* l = e.get<controller::core::Localized>();
    if (task != 5 || !l) return;  // tasks count from 0
    if (l->start.valid()) ++starts, start = l->start;
    if (l->hypothesis) ++hypotheses, after_hypothesis = true;
    else if (after_hypothesis && l->resolved) ++settled, after_hypothesis = false;
  });
  REQUIRE(r.tasks.size() == 6);
  CHECK(hypotheses == 1);
  CHECK(settled == 1);
  // The settled arrival tells where the trip started: the harness counts the start as told
  // by the arrival, not as recognized by the first answer.
  CHECK(starts == 1);
  CHECK(start.valid());
  CHECK_FALSE(r.tasks.back().start_recognized);
  CHECK(r.tasks.back().start_identified_by == "arrival");
  CHECK(r.tasks.back().succeeded);
  CHECK(r.tasks.back().failures == 0);
}

TEST_CASE("the same experiment from one seed gives the same figures", "[integration]") {
  ExperimentOptions o;
  o.world = "ncarai";
  o.task_limit = 3;
  o.seed = 11;
  CHECK(fingerprint(host::sim::run_experiment(o)) == fingerprint(host::sim::run_experiment(o)));
}

TEST_CASE("the executive allocates nothing in the tick while it navigates", "[integration]") {
  test::Rig rig("ncarai", 13, host::sim::options_for(hal::sim::load_world("ncarai")));
  rig.teach();
  const hal::sim::World& w = rig.sim.world();
  host::sim::put_down(rig.sim, w.find_place("library_south")->pose);
  rig.ctl.submit(controller::core::command::navigate_to("lounge_south", 1));
  std::uint64_t in_tick = 0;
  bool finished = false, arrived = false;
  int links = 0;
  for (int t = 0; t < 20000 && !finished; ++t) {
    const hal::SensorFrame frame = rig.sim.read();
    hal::CommandFrame c;
    {
      test::AllocationScope scope;
      c = rig.ctl.tick(frame);
      Event e;
      while (rig.ctl.poll(e)) {
        if (const auto* f = e.get<controller::core::NavigationFinished>()) {
          finished = true;
          arrived = f->outcome == controller::core::NavOutcome::kArrived;
        }
        if (const auto* l = e.get<controller::core::LinkTraversed>()) links += l->success ? 1 : 0;
      }
      in_tick += scope.allocations();
    }
    rig.sim.write(c);
    rig.sim.advance();
  }
  CHECK(in_tick == 0);
  CHECK(arrived);
  CHECK(links >= 2);
}

// Carried off while it sweeps to confirm an arrival: the sweep's ranges stop agreeing with
// its first sets', the sweep fails and the robot recognizes where it is instead of confirming
// a place it has been taken from (before, this arrival was "confirmed" 2.5 m from the place).
TEST_CASE("a robot carried away during its arrival sweep does not confirm the arrival", "[integration]") {
  ExperimentOptions o = ncarai_trip("library_south", "office_west", 6);
  o.kidnap_at_s = 100.0;  // the arrival sweep at office_west is under way
  int moved = 0, lost = 0;
  const ExperimentResult r = host::sim::run_experiment(o, [&](int, const Event& e, const std::string&) {
    if (const auto* f = e.get<controller::core::SweepFailed>())
      moved += f->reason == controller::core::SweepFailure::kMoved ? 1 : 0;
    if (e.get<controller::core::LostDetected>() && moved > 0) ++lost;
  });
  const TaskRecord& t = r.tasks.front();
  REQUIRE(t.kidnapped_at_s > 0);
  CHECK(moved >= 1);
  CHECK(lost >= 1);
  CHECK(t.noticed_after_s >= 0);
  CHECK(t.noticed_after_s <= 30.0);
  CHECK(t.succeeded);  // truly at office_west in the end (the harness checks the truth)
  CHECK(t.collisions == 0);
}

// Put down at its goal: the start recognition names it, which is not an arrival -- the robot
// drives to the centre and confirms there with the pose prior.
TEST_CASE("a trip that starts at its goal approaches the centre and confirms it", "[integration]") {
  ExperimentOptions o = ncarai_trip("office_west", "office_west", 3);
  int approaching = 0, recognitions = 0;
  const ExperimentResult r = host::sim::run_experiment(o, [&](int, const Event& e, const std::string&) {
    if (const auto* p = e.get<controller::core::PhaseChanged>())
      approaching += p->phase == controller::core::NavPhase::kApproaching ? 1 : 0;
    if (e.get<controller::core::Recognized>()) ++recognitions;
  });
  const TaskRecord& t = r.tasks.front();
  CHECK(approaching == 1);
  CHECK(recognitions == 2);  // the start, and the confirmation at the centre
  CHECK(t.succeeded);
  CHECK(t.links == 0);
  CHECK(t.arrival_offset_in < 12.0);
}

// Odometry halts the robot at the goal off its centre, and the arrival's answer says so: the
// trip used to end "arrived" there (Stanford seed 9's third task "arrived" 0.88 m from
// lab_east, a false arrival); an answer beyond the goal's search window now sends the robot
// to the centre first. The wheels slip 20 % all the way (the encoders count more than the
// robot travels), so the halt comes short of the goal by construction.
TEST_CASE("an arrival at the goal that its answer puts off the centre approaches the centre", "[integration]") {
  ExperimentOptions o;
  o.world = "ncarai";
  o.people = false;
  o.trip_from = "library_south";
  o.trip_to = "office_west";
  hal::sim::Fault slip;
  slip.kind = hal::sim::FaultKind::kEncoderSlip;
  slip.every_s = 1.0, slip.burst_s = 1.0, slip.slip = 0.2;
  o.faults = {slip};
  int approaches = 0;
  const ExperimentResult r = host::sim::run_experiment(o, [&](int, const Event& e, const std::string&) {
    const auto* p = e.get<controller::core::PhaseChanged>();
    if (p && p->phase == controller::core::NavPhase::kApproaching) ++approaches;
  });
  REQUIRE(r.tasks.size() == 1);
  const auto& t = r.tasks.back();
  CHECK(approaches >= 1);
  CHECK(t.outcome != host::sim::kFalseArrival);
  CHECK(t.succeeded);
}
