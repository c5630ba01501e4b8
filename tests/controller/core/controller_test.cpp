#include <catch2/catch.hpp>

#include <cmath>
#include <string>
#include <vector>

#include "controller/core/controller.hpp"
#include "hal/io/robot_config_file.hpp"
#include "hal/sim/simulator.hpp"
#include "tests/support/alloc_counter.hpp"

using namespace magellan;
namespace command = controller::core::command;
using controller::core::Command;
using controller::core::Controller;
using controller::core::ControllerOptions;
using controller::core::Event;
using controller::core::EventType;

namespace {
hal::sim::Simulator make_sim(std::uint64_t seed) {
  return hal::sim::Simulator(hal::sim::load_world("ncarai"), hal::io::default_robot_config(),
                             hal::sim::default_sim_config(), seed);
}
Command go_to(hal::Vec2 p, std::uint32_t id) { return command::go_to({p.x, p.y, 0.0}, false, id); }
Command set_pose(const hal::Pose2& p) { return command::set_pose(p); }
}  // namespace

TEST_CASE("controller options are validated before anything is reserved", "[unit]") {
  const hal::RobotConfig robot = hal::io::default_robot_config();
  ControllerOptions o;
  REQUIRE_NOTHROW(Controller(robot, o));
  o.max_places = 0;
  CHECK_THROWS_WITH(Controller(robot, o), Catch::Contains("max_places"));
  o = ControllerOptions{};
  o.grid.width = 127;
  CHECK_THROWS_WITH(Controller(robot, o), Catch::Contains("even"));
  o = ControllerOptions{};
  o.motion.creep_speed_mps = 1.0;  // above cruise speed
  CHECK_THROWS_WITH(Controller(robot, o), Catch::Contains("creep_speed_mps"));
}

TEST_CASE("the inbox and outbox have fixed capacity", "[unit]") {
  ControllerOptions o;
  o.inbox_capacity = 3;
  o.outbox_capacity = 2;
  Controller ctl(hal::io::default_robot_config(), o);
  const Command stop = command::stop();
  CHECK(ctl.submit(stop));
  CHECK(ctl.submit(stop));
  CHECK(ctl.submit(stop));
  CHECK_FALSE(ctl.submit(stop));  // full: refused, not grown
  hal::SensorFrame f;  // each tick a period later: a repeated frame is not used (docs/faults.md)
  ctl.tick(f);
  CHECK(ctl.submit(stop));  // drained by the tick

  f.timestamp_us += ctl.robot().period_us;
  ctl.tick(f);
  Event drained;
  while (ctl.poll(drained)) {}
  // Three pose definitions make three events; the third does not fit and is counted.
  for (int i = 0; i < 3; ++i) ctl.submit(set_pose({1.0 * i, 0, 0}));
  f.timestamp_us += ctl.robot().period_us;
  ctl.tick(f);
  Event e;
  int n = 0;
  while (ctl.poll(e)) ++n;
  CHECK(n == 2);
  CHECK(ctl.snapshot().events_dropped == 1);
}

TEST_CASE("set pose redefines the encoders through the command frame", "[integration]") {
  auto sim = make_sim(3);
  Controller ctl(sim.config(), ControllerOptions{});
  const hal::Pose2 p{2.5, 1.25, hal::deg_to_rad(30)};
  ctl.submit(set_pose(p));
  hal::CommandFrame c = ctl.tick(sim.read());
  CHECK(c.define_position);
  CHECK(c.define_angle);
  sim.write(c);
  sim.advance();
  const hal::SensorFrame& f = sim.read();
  CHECK(f.encoder_x_m == Approx(2.5).margin(0.003));
  CHECK(f.encoder_y_m == Approx(1.25).margin(0.003));
  CHECK(hal::wrap_angle(f.encoder_steering_rad - p.theta) == Approx(0).margin(0.002));
  ctl.tick(f);
  CHECK(ctl.snapshot().odometry.distance_m == Approx(0).margin(1e-9));  // a definition is no travel
}

TEST_CASE("go-to-pose drives the simulated robot to the goal by odometry", "[integration]") {
  auto sim = make_sim(5);
  sim.set_people_enabled(false);
  const hal::sim::World& w = sim.world();
  Controller ctl(sim.config(), ControllerOptions{});
  ctl.submit(set_pose(w.start));
  REQUIRE(w.tour.size() >= 1);
  const hal::Vec2 goal = w.tour.front();
  ctl.submit(go_to(goal, 7));
  bool reached = false;
  for (int t = 0; t < 3000 && !reached; ++t) {
    const hal::CommandFrame c = ctl.tick(sim.read());
    CHECK(std::abs(c.translation_mps) <= sim.config().base.max_translation_mps + 1e-9);
    sim.write(c);
    sim.advance();
    Event e;
    while (ctl.poll(e)) {
      if (e.type() == EventType::kGoalReached) {
        CHECK(e.command_id == 7);
        reached = true;
      }
    }
  }
  REQUIRE(reached);
  const hal::Pose2 odo = ctl.snapshot().odometry.pose;
  CHECK((odo.translation() - goal).norm() <= ControllerOptions{}.motion.arrive_tolerance_m + 0.01);
  // Truth is near the goal too: odometry error over a few metres is small but real.
  CHECK((sim.truth().pose.translation() - goal).norm() < 0.5);
}

TEST_CASE("tick performs no heap allocation over 10,000 ticks", "[integration]") {
  auto sim = make_sim(11);
  const hal::sim::World& w = sim.world();
  Controller ctl(sim.config(), ControllerOptions{});
  ctl.submit(set_pose(w.start));
  std::size_t next = 0;
  std::uint32_t id = 0;
  ctl.submit(go_to(w.tour[next++ % w.tour.size()], ++id));

  std::uint64_t in_tick = 0, goals = 0;
  for (int t = 0; t < 10000; ++t) {
    const hal::SensorFrame frame = sim.read();
    hal::CommandFrame c;
    {
      test::AllocationScope scope;
      c = ctl.tick(frame);
      Event e;
      while (ctl.poll(e)) {
        if (e.type() == EventType::kGoalReached || e.type() == EventType::kGoalFailed) {
          ++goals;
          ctl.submit(go_to(w.tour[next++ % w.tour.size()], ++id));
        }
      }
      in_tick += scope.allocations();
    }
    sim.write(c);
    sim.advance();
  }
  CHECK(in_tick == 0);
  CHECK(goals > 3);  // the robot really drove through the tour meanwhile
  CHECK(ctl.snapshot().ticks == 10000);
}

TEST_CASE("identical inputs give identical controller state", "[integration]") {
  auto run = [](std::uint64_t seed) {
    auto sim = make_sim(seed);
    Controller ctl(sim.config(), ControllerOptions{});
    // A sweep makes the state depend on what the sensors saw, not only on the commands.
    const std::string& room = sim.world().rooms.front().name;
    ctl.submit(command::set_pose(sim.world().start, room));
    ctl.submit(command::add_room_viewpoint(room));
    bool sent = false;
    for (int t = 0; t < 600; ++t) {
      if (!sent && ctl.snapshot().activity == controller::core::Activity::kIdle && t > 1) {
        ctl.submit(go_to(sim.world().tour.front(), 1));
        sent = true;
      }
      const hal::CommandFrame c = ctl.tick(sim.read());
      sim.write(c);
      sim.advance();
      Event e;
      while (ctl.poll(e)) {}
    }
    return ctl.state_hash();
  };
  const std::uint64_t a = run(21);
  CHECK(a == run(21));
  CHECK(a != run(22));
}

// Teaching sweeps, the look-alike comparison that follows them, and recognitions with and
// without a pose prior (the uncertainty fit and probe included) all run inside tick().
TEST_CASE("teaching and the look-alike comparison and recognition allocate nothing in tick", "[integration]") {
  auto sim = make_sim(12);
  const hal::sim::World& w = sim.world();
  Controller ctl(sim.config(), ControllerOptions{});
  const std::string room = w.rooms.front().name;
  const hal::Pose2 start = w.start;
  const hal::Pose2 other{start.x + 1.2, start.y, start.theta};
  const std::vector<Command> script = {
      command::set_pose(start, room),       command::add_room_viewpoint(room),
      command::teach_place("a", room),      command::go_to(other, false, 2),
      command::teach_place("b", room),      command::recognize(false, 3),
      command::recognize_with_pose_prior(0.5, false, 4)};
  // Each command ends in one event of its own; the next is sent when it has.
  auto ends_command = [](EventType t) {
    return t == EventType::kPoseDefined || t == EventType::kViewpointAdded ||
           t == EventType::kPlaceTaught || t == EventType::kGoalReached ||
           t == EventType::kGoalFailed || t == EventType::kRecognized;
  };
  std::size_t next = 0, ended = 0;
  std::uint64_t in_tick = 0;
  int similarity = 0, recognized = 0, rejected = 0;
  for (int t = 0; t < 40000 && recognized < 2 && rejected == 0; ++t) {
    if (next < script.size() && next == ended) ctl.submit(script[next++]);
    const hal::SensorFrame frame = sim.read();
    hal::CommandFrame c;
    {
      test::AllocationScope scope;
      c = ctl.tick(frame);
      Event e;
      while (ctl.poll(e)) {
        similarity += e.type() == EventType::kPlaceSimilarityUpdated;
        recognized += e.type() == EventType::kRecognized;
        rejected += e.type() == EventType::kCommandRejected;
        ended += ends_command(e.type());
      }
      in_tick += scope.allocations();
    }
    sim.write(c);
    sim.advance();
  }
  CHECK(in_tick == 0);
  CHECK(rejected == 0);
  CHECK(similarity >= 2);  // both places compared with each other
  CHECK(recognized == 2);
}
