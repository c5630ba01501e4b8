// The failsafes on the controller's input (docs/faults.md): frames not used, readings dropped,
// stale input stopping the robot, sensors judged faulty and left out, a stalled turret failing
// its sweep -- and the state staying finite, without allocation, under every injected fault.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "controller/core/controller.hpp"
#include "controller/core/frame_guard.hpp"
#include "hal/io/robot_config_file.hpp"
#include "hal/sim/fault.hpp"
#include "hal/sim/simulator.hpp"
#include "host/sim/teaching.hpp"
#include "tests/support/alloc_counter.hpp"

using namespace magellan;
namespace cc = controller::core;
namespace command = cc::command;
using cc::Controller;
using cc::ControllerOptions;
using cc::Event;
using cc::EventType;
using hal::sim::parse_fault_spec;

namespace {

hal::sim::Simulator make_sim(std::uint64_t seed) {
  return hal::sim::Simulator(hal::sim::load_world("ncarai"), hal::io::default_robot_config(),
                             hal::sim::default_sim_config(), seed);
}

// A controller on the simulator, ticked by hand so a test sees every command.
struct Bench {
  explicit Bench(std::uint64_t seed = 5) : sim(make_sim(seed)), ctl(sim.config(), ControllerOptions{}) {
    sim.set_people_enabled(false);
    const hal::sim::World& w = sim.world();
    room = w.room_at(w.start.translation())->name;
    ctl.submit(command::set_pose(w.room_at(w.start.translation())->frame.inverse() * w.start, room));
  }
  hal::CommandFrame tick() {
    const hal::CommandFrame c = ctl.tick(sim.read());
    sim.write(c);
    sim.advance();
    Event e;
    while (ctl.poll(e)) events.push_back(e);
    return c;
  }
  const Event* last(EventType t) const {
    for (auto it = events.rbegin(); it != events.rend(); ++it)
      if (it->type() == t) return &*it;
    return nullptr;
  }
  int count(EventType t) const {
    int n = 0;
    for (const Event& e : events) n += e.type() == t;
    return n;
  }
  // Ticks until an event of the kind comes (false after max ticks).
  bool until(EventType t, int max_ticks) {
    const int before = count(t);
    for (int i = 0; i < max_ticks; ++i) {
      tick();
      if (count(t) > before) return true;
    }
    return false;
  }

  hal::sim::Simulator sim;
  Controller ctl;
  std::string room;
  std::vector<Event> events;
};

hal::SensorFrame frame_at(std::uint64_t t_us) {
  hal::SensorFrame f;
  f.timestamp_us = t_us;
  f.sonar_fresh = 0xFFFF;
  f.ir_fresh = 0xFFFF;
  for (float& r : f.sonar_range_m) r = 2.0f;
  for (float& r : f.ir_range_m) r = 0.5f;
  f.laser_count = 21;
  for (int k = 0; k < 21; ++k) f.laser_range_m[k] = 3.0f;
  return f;
}

bool finite(const hal::Pose2& p) { return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.theta); }

}  // namespace

TEST_CASE("the frame guard uses frames that advance on time, without their bad readings", "[unit]") {
  const hal::RobotConfig robot = hal::io::default_robot_config();
  cc::FrameGuard g(cc::FrameGuardOptions{}, robot);
  hal::SensorFrame clean;
  CHECK(g.check(frame_at(1000000), &clean) == cc::FrameVerdict::kUse);
  CHECK(g.check(frame_at(1100000), &clean) == cc::FrameVerdict::kUse);
  CHECK(g.check(frame_at(1100000), &clean) == cc::FrameVerdict::kNotAdvancing);  // repeated
  CHECK(g.age_us() == 100000);
  CHECK_FALSE(g.stale());
  CHECK(g.check(frame_at(1050000), &clean) == cc::FrameVerdict::kNotAdvancing);  // older still
  CHECK_FALSE(g.stale());                                                        // 0.2 s without
  CHECK(g.check(frame_at(1100000), &clean) == cc::FrameVerdict::kNotAdvancing);
  CHECK(g.stale());                                                              // 0.3 s: stale
  // Frames that advance but lag the tick clock by more than 0.15 s are late.
  CHECK(g.check(frame_at(1200000), &clean) == cc::FrameVerdict::kLate);
  CHECK(g.check(frame_at(1600000), &clean) == cc::FrameVerdict::kUse);  // on time again
  CHECK(g.age_us() == 0);
  CHECK(g.gap_us() == 0);
  // A frame far ahead of the tick clock: frames were lost.
  CHECK(g.check(frame_at(2100000), &clean) == cc::FrameVerdict::kUse);
  CHECK(g.gap_us() == 400000);
  // Encoders that are not numbers: the frame is not used at all.
  hal::SensorFrame f = frame_at(2200000);
  f.encoder_x_m = std::numeric_limits<double>::quiet_NaN();
  CHECK(g.check(f, &clean) == cc::FrameVerdict::kNotFinite);
  // Readings that are not numbers, negative or absurd are dropped; the rest is used.
  f = frame_at(2300000);
  f.sonar_range_m[3] = std::numeric_limits<float>::infinity();
  f.ir_range_m[4] = -1.0f;
  f.laser_range_m[7] = std::numeric_limits<float>::quiet_NaN();
  REQUIRE(g.check(f, &clean) == cc::FrameVerdict::kUse);
  CHECK((clean.sonar_fresh & (1u << 3)) == 0);
  CHECK((clean.ir_fresh & (1u << 4)) == 0);
  CHECK(clean.laser_count == 0);
  CHECK(clean.sonar_fresh == 0xFFFF - (1u << 3));
  CHECK(g.dropped().sonar == 1);
  CHECK(g.dropped().ir == 1);
  CHECK(g.dropped().laser_scan);
  // At and a little beyond max range a reading means no return: kept.
  f = frame_at(2400000);
  f.sonar_range_m[0] = static_cast<float>(robot.sonar.max_range_m * 1.01);
  REQUIRE(g.check(f, &clean) == cc::FrameVerdict::kUse);
  CHECK_FALSE(g.any_dropped());
}

TEST_CASE("stale input stops the robot within the configured time, and it drives on after", "[integration]") {
  Bench b;
  const hal::sim::World& w = b.sim.world();
  b.ctl.submit(command::go_to(hal::Pose2(w.room_at(w.start.translation())->frame.inverse().apply(w.tour[1]).x,
                                         w.room_at(w.start.translation())->frame.inverse().apply(w.tour[1]).y, 0.0)));
  for (int i = 0; i < 400 && b.sim.truth().translation_mps < 0.35; ++i) b.tick();
  REQUIRE(b.sim.truth().translation_mps >= 0.35);  // cruising
  const double stale_s = ControllerOptions{}.guard.stale_after_s;
  const hal::BaseConfig& base = b.sim.config().base;
  b.sim.inject_faults({parse_fault_spec("frame-repeat:probability=1,duration=3")});
  const std::uint64_t fresh_us = b.sim.read().timestamp_us;  // the last frame that will come
  double stopped_after_s = -1.0;
  for (int i = 0; i < 25; ++i) {
    const std::uint64_t now = b.sim.now_us();
    const hal::CommandFrame c = b.tick();
    // The first tick more than the configured time after the last frame used commands zero.
    const double age_s = static_cast<double>(now - fresh_us) * 1e-6;
    if (age_s > stale_s + 1e-9) {
      CHECK(c.translation_mps == 0.0);
      CHECK(c.steering_radps == 0.0);
      CHECK(c.turret_radps == 0.0);
    } else {
      CHECK(c.translation_mps > 0.0);  // held for the short gaps a robot rides through
    }
    if (stopped_after_s < 0 && b.sim.truth().translation_mps == 0.0)
      stopped_after_s = static_cast<double>(b.sim.now_us() - fresh_us) * 1e-6;
  }
  REQUIRE(b.last(EventType::kInputStale) != nullptr);
  CHECK(b.count(EventType::kInputStale) == 1);
  CHECK(b.last(EventType::kInputStale)->get<cc::InputStale>()->age_us == 300000);
  CHECK(b.ctl.snapshot().input_stale);
  // At rest no later than a period after the stale time plus braking from the fastest speed
  // at the base's deceleration.
  REQUIRE(stopped_after_s > 0.0);
  const double period_s = b.sim.config().period_s();
  CHECK(stopped_after_s <= stale_s + period_s + base.max_translation_mps / base.max_translation_accel + period_s + 1e-9);
  // Fresh frames again: the controller says so and the robot reaches its goal.
  REQUIRE(b.until(EventType::kInputRestored, 40));
  CHECK_FALSE(b.ctl.snapshot().input_stale);
  CHECK(b.until(EventType::kGoalReached, 3000));
}

TEST_CASE("late frames are not used; a robot on late frames stops", "[integration]") {
  Bench b;
  b.tick();
  b.sim.inject_faults({parse_fault_spec("frame-late:delay=0.5,duration=2")});
  const std::uint64_t used = b.ctl.snapshot().timestamp_us;
  for (int i = 0; i < 15; ++i) b.tick();
  CHECK(b.ctl.snapshot().timestamp_us == used + 100000);  // nothing used since the fault began
  REQUIRE(b.last(EventType::kFrameRejected) != nullptr);
  CHECK(b.ctl.snapshot().input_stale);
  for (int i = 0; i < 15; ++i) b.tick();
  CHECK_FALSE(b.ctl.snapshot().input_stale);
}

TEST_CASE("missing frames are reported with the gap", "[integration]") {
  Bench b;
  b.tick();
  b.sim.inject_faults({parse_fault_spec("frame-missing:probability=1,frames=3,duration=0.15")});
  for (int i = 0; i < 5; ++i) b.tick();
  REQUIRE(b.last(EventType::kFramesMissed) != nullptr);
  CHECK(b.last(EventType::kFramesMissed)->get<cc::FramesMissed>()->gap_us == 300000);
}

TEST_CASE("a stuck sonar is judged in its first sweep and none of its readings is fused", "[integration]") {
  Bench b;
  b.tick();
  b.sim.inject_faults({parse_fault_spec("sonar-stuck:sensor=3,range=1.5")});
  b.ctl.submit(command::add_room_viewpoint(b.room, 1));
  REQUIRE(b.until(EventType::kViewpointAdded, 3000));
  const Event* e = b.last(EventType::kSensorExcluded);
  REQUIRE(e != nullptr);
  const auto* x = e->get<cc::SensorExcluded>();
  CHECK(x->kind == cc::SensorKind::kSonar);
  CHECK(x->fault == cc::SensorFault::kStuck);
  CHECK(x->first == 3);
  CHECK(x->count == 1);
  CHECK(b.ctl.snapshot().sonar_excluded == (1u << 3));
  CHECK(b.count(EventType::kSensorExcluded) == 1);  // no other sensor was judged faulty
}

TEST_CASE("a blank sector of the laser is judged and left out", "[integration]") {
  Bench b;
  b.tick();
  b.sim.inject_faults({parse_fault_spec("laser-sector:from=-5,to=0")});
  b.ctl.submit(command::add_room_viewpoint(b.room, 1));
  REQUIRE(b.until(EventType::kViewpointAdded, 3000));
  REQUIRE(b.count(EventType::kSensorExcluded) >= 1);
  int rays = 0;
  for (const Event& e : b.events)
    if (const auto* x = e.get<cc::SensorExcluded>()) {
      CHECK(x->kind == cc::SensorKind::kLaser);
      CHECK(x->fault == cc::SensorFault::kBlank);
      CHECK(x->first + x->count <= 11);
      rays += x->count;
    }
  CHECK(rays == 11);
  CHECK(b.ctl.snapshot().laser_rays_excluded == 11);
}

TEST_CASE("a laser that stops scanning is reported silent, and back when it scans", "[integration]") {
  Bench b;
  b.tick();
  b.sim.inject_faults({parse_fault_spec("laser-dropout:probability=1,duration=4")});
  for (int i = 0; i < 30; ++i) b.tick();
  REQUIRE(b.last(EventType::kSensorExcluded) != nullptr);
  CHECK(b.last(EventType::kSensorExcluded)->get<cc::SensorExcluded>()->fault == cc::SensorFault::kSilent);
  CHECK(b.ctl.snapshot().laser_silent);
  for (int i = 0; i < 20; ++i) b.tick();
  CHECK_FALSE(b.ctl.snapshot().laser_silent);
  CHECK(b.last(EventType::kSensorRestored) != nullptr);
}

TEST_CASE("a stalled turret fails the sweep within its stall time, with the reason", "[integration]") {
  Bench b;
  b.tick();
  b.sim.inject_faults({parse_fault_spec("turret-stall")});
  b.ctl.submit(command::recognize(false, 4));
  const int stall_ticks = ControllerOptions{}.sweep.stall_ticks;
  REQUIRE(b.until(EventType::kSweepFailed, stall_ticks + 5));
  const Event* e = b.last(EventType::kSweepFailed);
  CHECK(e->command_id == 4);
  CHECK(e->get<cc::SweepFailed>()->reason == cc::SweepFailure::kTurretStalled);
  CHECK(b.ctl.snapshot().activity == cc::Activity::kIdle);
}

TEST_CASE("a sweep whose laser sets hold no scan fails instead of answering from sonar alone", "[integration]") {
  Bench b;
  b.tick();
  b.sim.inject_faults({parse_fault_spec("laser-dropout:probability=1")});
  b.ctl.submit(command::recognize(false, 6));
  REQUIRE(b.until(EventType::kSweepFailed, 3000));
  CHECK(b.last(EventType::kSweepFailed)->get<cc::SweepFailed>()->reason == cc::SweepFailure::kNoLaser);
  CHECK(b.count(EventType::kRecognized) == 0);
}

TEST_CASE("a robot carried away during its sweep fails the sweep instead of answering", "[integration]") {
  // Half a sweep in one room and half in another make a grid of neither; recognition on it
  // would name the first room's place with a pose the robot is not at.
  Bench b;
  b.tick();
  b.ctl.submit(command::recognize(false, 8));
  const int sets = ControllerOptions{}.sweep.sonar_sets + ControllerOptions{}.sweep.laser_sets;
  for (int i = 0; i < 3000 && b.ctl.snapshot().sweep_sets_taken < sets / 2; ++i) b.tick();
  REQUIRE(b.ctl.snapshot().sweep_sets_taken >= sets / 2);
  const hal::sim::World& w = b.sim.world();
  const hal::sim::Room* here = w.room_at(b.sim.truth().pose.translation());
  const hal::sim::Place* elsewhere = nullptr;
  for (const hal::sim::Place& p : w.places)
    if (p.room != here->name) elsewhere = &p;
  REQUIRE(elsewhere != nullptr);
  host::sim::put_down(b.sim, elsewhere->pose);
  // Found by the next set whose bearings line up with the first one's (a quarter turn at most).
  REQUIRE(b.until(EventType::kSweepFailed, 400));
  const Event* e = b.last(EventType::kSweepFailed);
  CHECK(e->command_id == 8);
  CHECK(e->get<cc::SweepFailed>()->reason == cc::SweepFailure::kMoved);
  CHECK(b.count(EventType::kRecognized) == 0);
  CHECK(b.ctl.snapshot().sweep_still_agreement < ControllerOptions{}.sweep.still.min_agreement);
}

TEST_CASE("sweeps among people walking by are not taken for a moved base", "[integration]") {
  Bench b(11);
  b.sim.set_people_enabled(true);
  b.tick();
  for (int k = 0; k < 3; ++k) {
    b.ctl.submit(command::recognize(false, 20 + static_cast<std::uint32_t>(k)));
    REQUIRE(b.until(EventType::kRecognized, 4000));
    CHECK(b.ctl.snapshot().sweep_still_agreement >= ControllerOptions{}.sweep.still.min_agreement);
  }
  CHECK(b.count(EventType::kSweepFailed) == 0);
}

TEST_CASE("a bumper stuck pressed is left out of motion after a few back-offs", "[integration]") {
  Bench b;
  const hal::sim::World& w = b.sim.world();
  const hal::Vec2 goal = w.room_at(w.start.translation())->frame.inverse().apply(w.tour[1]);
  b.tick();
  b.sim.inject_faults({parse_fault_spec("bumper-stuck:sensor=0")});
  b.ctl.submit(command::go_to({goal.x, goal.y, 0.0}, false, 8));
  REQUIRE(b.until(EventType::kGoalReached, 4000));
  CHECK(b.count(EventType::kGoalFailed) == 0);
  const Event* e = b.last(EventType::kSensorExcluded);
  REQUIRE(e != nullptr);
  CHECK(e->get<cc::SensorExcluded>()->kind == cc::SensorKind::kBumper);
  CHECK(e->get<cc::SensorExcluded>()->first == 0);
  CHECK(b.ctl.snapshot().bumpers_excluded == 1u);
  CHECK(b.sim.stats().collisions == 0);  // the truth: it touched nothing
}

namespace {

// Drives the tour with one fault armed after a room sweep; checks that every command and the
// pose stay finite and that tick allocates nothing.
void drive_under(const std::string& spec, int ticks) {
  INFO("fault " << spec);
  Bench b(7);
  b.ctl.submit(command::add_room_viewpoint(b.room, 1));
  REQUIRE(b.until(EventType::kViewpointAdded, 3000));
  b.sim.inject_faults({parse_fault_spec(spec)});
  const hal::sim::World& w = b.sim.world();
  const hal::Pose2 frame = w.room_at(w.start.translation())->frame;
  std::size_t next = 0;
  std::uint64_t allocations = 0;
  auto leg = [&] {
    const hal::Vec2 g = frame.inverse().apply(w.tour[next++ % w.tour.size()]);
    b.ctl.submit(command::go_to({g.x, g.y, 0.0}, false, static_cast<std::uint32_t>(next)));
  };
  leg();
  for (int t = 0; t < ticks; ++t) {
    const hal::SensorFrame f = b.sim.read();
    hal::CommandFrame c;
    {
      test::AllocationScope scope;
      c = b.ctl.tick(f);
      allocations += scope.allocations();
    }
    REQUIRE(std::isfinite(c.translation_mps));
    REQUIRE(std::isfinite(c.steering_radps));
    REQUIRE(std::isfinite(c.turret_radps));
    if (c.define_position) REQUIRE((std::isfinite(c.define_x_m) && std::isfinite(c.define_y_m)));
    if (c.define_angle) REQUIRE((std::isfinite(c.define_steering_rad) && std::isfinite(c.define_turret_rad)));
    b.sim.write(c);
    b.sim.advance();
    Event e;
    while (b.ctl.poll(e))
      if (e.type() == EventType::kGoalReached || e.type() == EventType::kGoalFailed) leg();
    const cc::Snapshot& s = b.ctl.snapshot();
    REQUIRE(finite(s.odometry.pose));
    REQUIRE(std::isfinite(s.odometry.distance_m));
    REQUIRE(std::isfinite(s.odometry.turret_rad));
    REQUIRE(std::isfinite(s.translation_scale));
  }
  CHECK(allocations == 0);
  (void)b.ctl.state_hash();
}

const std::vector<std::string>& every_fault() {
  static const std::vector<std::string> f = {
      "sonar-dead:sensor=0",        "sonar-stuck:sensor=2,range=0.4", "sonar-noisy:sensor=1,sigma=1",
      "ir-stuck:sensor=0,range=0.1", "laser-dropout:probability=0.7", "laser-sector:from=-5,to=5",
      "turret-stall",               "encoder-slip:every=5,burst=2,slip=0.5", "bumper-stuck:sensor=0",
      "frame-late:delay=0.3,start=5,duration=10", "frame-repeat:probability=0.3",
      "frame-missing:probability=0.1,frames=4",   "frame-garbage:probability=0.3"};
  return f;
}

}  // namespace

TEST_CASE("under every injected fault the state stays finite and tick allocates nothing", "[integration]") {
  for (const std::string& spec : every_fault()) drive_under(spec, 3000);
}

TEST_CASE("under every injected fault the state stays finite over long runs", "[slow]") {
  for (const std::string& spec : every_fault()) drive_under(spec, 30000);
}
