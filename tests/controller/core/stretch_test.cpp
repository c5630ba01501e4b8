// The controller on a robot with a laser fixed to its base and no sonar or IR (a CARMEN log):
// turret sweeps still work, places and recognition grids come from stretches of travel, room
// grids may be larger than the others, and none of it allocates in a tick.
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "controller/core/controller.hpp"
#include "hal/carmen/carmen_backend.hpp"
#include "tests/support/alloc_counter.hpp"
#include <array>
#include "tests/support/log_scenes.hpp"

using namespace magellan;
namespace command = controller::core::command;
using controller::core::Controller;
using controller::core::ControllerOptions;
using controller::core::Event;
using controller::core::EventType;
using controller::core::RejectReason;
using controller::core::Stretch;

namespace {

// Along the test building's corridor eastwards, back westwards 0.2 m to the south, and east
// again 0.15 m north of the first pass: scans 0.3 m apart, 67 a pass.
hal::carmen::CarmenLog three_passes() {
  std::vector<hal::Pose2> poses = test::line_poses({-10.0, 0.1}, {10.0, 0.1}, 67);
  const std::vector<hal::Pose2> back = test::line_poses({10.0, -0.1}, {-10.0, -0.1}, 67);
  const std::vector<hal::Pose2> again = test::line_poses({-10.0, 0.25}, {10.0, 0.25}, 67);
  poses.insert(poses.end(), back.begin(), back.end());
  poses.insert(poses.end(), again.begin(), again.end());
  return test::scene_log(test::test_building(), poses);
}

// One tick, its events into `out` (at most out.size()); the allocations it made are added to
// *allocations. Nothing in here allocates but the tick itself could.
int tick_counting(Controller& ctl, const hal::SensorFrame& frame, hal::CommandFrame* command,
                  std::array<Event, 64>& out, std::uint64_t* allocations) {
  const test::AllocationScope scope;
  *command = ctl.tick(frame);
  int n = 0;
  Event e;
  while (ctl.poll(e))
    if (n < static_cast<int>(out.size())) out[static_cast<std::size_t>(n++)] = e;
  *allocations += scope.allocations();
  return n;
}

// The robot's clock for a new play of the log with a controller that has run: on from where
// the last play left it, as host::carmen::LogPlayer keeps it (a frame whose timestamp does not
// advance is not used, docs/faults.md).
std::uint64_t clock_on(const Controller& ctl) {
  return ctl.snapshot().ticks > 0 ? ctl.snapshot().timestamp_us + ctl.robot().period_us : 0;
}

// Runs a controller on the log from scan `first` until an event of kind t (returned).
Event play_until(Controller& ctl, const hal::carmen::CarmenLog& log, std::size_t first, EventType t,
                 const std::vector<controller::core::Command>& commands, std::uint64_t* allocations = nullptr) {
  hal::carmen::CarmenBackend backend(log, ctl.robot(), {}, first, clock_on(ctl));
  for (const auto& c : commands) REQUIRE(ctl.submit(c));
  std::uint64_t counted = 0;
  std::array<Event, 64> events;
  for (int k = 0; k < 5000; ++k) {
    hal::CommandFrame out;
    const int n = tick_counting(ctl, backend.read(), &out, events, &counted);
    backend.write(out);
    backend.advance();
    for (int i = 0; i < n; ++i) {
      REQUIRE(events[static_cast<std::size_t>(i)].type() != EventType::kCommandRejected);
      if (events[static_cast<std::size_t>(i)].type() == t) {
        if (allocations) *allocations += counted;
        return events[static_cast<std::size_t>(i)];
      }
    }
  }
  FAIL("no event of the kind came");
  return Event{};
}

ControllerOptions log_options() {
  ControllerOptions o;
  o.stretch_capacity = 25;
  o.room_width = 240;  // 28.6 m: the building is 24 m long
  o.room_height = 120;
  return o;
}

// The place at scan 41 (x = 2.4), taught from the scans 7.5 m either side -- a laser fixed to
// the base sees only ahead, and a grid seen from both ways needs scans from across its 15 m --
// the operator giving the pose at the stretch's first scan, the odometry (exact here) the rest.
controller::core::PlaceTaught teach_middle(Controller& ctl, const hal::carmen::CarmenLog& log) {
  const Event taught = play_until(ctl, log, 16, EventType::kPlaceTaught,
                                  {command::set_pose(log.scans[16].robot, "building"),
                                   command::teach_place_over("middle", "building", Stretch{51, 25})});
  return *taught.get<controller::core::PlaceTaught>();
}

// Recognizes over the 51 scans from `first`, centred on the 26th; the answer and its error.
controller::core::Recognized recognize_from(Controller& ctl, const hal::carmen::CarmenLog& log, std::size_t first,
                                            double* error_m, double* error_rad) {
  const Event e = play_until(ctl, log, first, EventType::kRecognized, {command::recognize_over(Stretch{51, 25})});
  const auto& r = *e.get<controller::core::Recognized>();
  // The answer is the robot at the stretch's centre scan, in the room frame.
  const hal::Pose2& truth = log.scans[first + 25].robot;
  *error_m = std::hypot(r.result.pose_in_room.x - truth.x, r.result.pose_in_room.y - truth.y);
  *error_rad = std::abs(hal::wrap_angle(r.result.pose_in_room.theta - truth.theta));
  return r;
}

}  // namespace

TEST_CASE("carmen robot: a place taught over a stretch is recognized over a later pass", "[integration]") {
  const hal::carmen::CarmenLog log = three_passes();
  Controller ctl(hal::carmen::robot_config(log), log_options());
  const controller::core::PlaceTaught p = teach_middle(ctl, log);
  CHECK(p.pose.x == Approx(log.scans[41].robot.x).margin(1e-6));
  CHECK(p.pose.theta == Approx(0.0).margin(1e-9));
  CHECK(ctl.map().room(p.room).grid.width() == 240);  // the room grid, not the place grid's 128
  CHECK(ctl.map().place(p.place).grid.width() == 128);
  // The third pass, 0.15 m to the north, recognized with no prior.
  double err = 0.0, rad = 0.0;
  const controller::core::Recognized r = recognize_from(ctl, log, 134 + 16, &err, &rad);
  INFO("status " << controller::recognition::to_string(r.result.status) << " score " << r.result.score);
  CHECK(r.result.status == controller::recognition::RecognitionStatus::kRecognized);
  CHECK(r.place_name.view() == "middle");
  CHECK(err < 0.1524);
  CHECK(rad < hal::deg_to_rad(3.0));
}

TEST_CASE("carmen robot: the corridor profile makes a pass the other way ambiguous where it slides along the corridor", "[integration]") {
  const hal::carmen::CarmenLog log = three_passes();
  ControllerOptions o = log_options();
  o.recognition.profile_cells = 2;
  Controller ctl(hal::carmen::robot_config(log), o);
  teach_middle(ctl, log);
  // Back west along the corridor: a forward laser sees each door and pillar from the other
  // side, the match is pinned across the corridor and not along it.
  double err = 0.0, rad = 0.0;
  const controller::core::Recognized r = recognize_from(ctl, log, 67, &err, &rad);
  INFO("status " << controller::recognition::to_string(r.result.status) << " error " << err << " m, deficits "
                 << r.result.deficit_x << " " << r.result.deficit_y);
  // Along the corridor (the place grid's x) a slide loses nothing; across it, plenty.
  CHECK(r.result.deficit_x < 0);
  CHECK(r.result.deficit_y > 100);
  // Never a confident answer that is wrong.
  const bool right = r.place_name.view() == "middle" && err < 0.1524 && rad < hal::deg_to_rad(3.0);
  CHECK((r.result.status != controller::recognition::RecognitionStatus::kRecognized || right));
  CHECK(r.result.status == controller::recognition::RecognitionStatus::kAmbiguous);
}

TEST_CASE("carmen robot: stretches the controller cannot hold are refused with a reason", "[unit]") {
  const hal::carmen::CarmenLog log = three_passes();
  Controller ctl(hal::carmen::robot_config(log), log_options());
  hal::carmen::CarmenBackend backend(log, ctl.robot(), {});
  ctl.submit(command::set_pose({}, "building"));
  ctl.submit(command::teach_place_over("a", "building", Stretch{60, 26}));  // 26 held > 25
  ctl.submit(command::recognize_over(Stretch{5, 5}));                      // centre not a scan
  ctl.submit(command::add_room_stretch("building", 3));                    // fine
  ctl.submit(command::recognize_over(Stretch{5, 2}));                      // busy now
  ctl.tick(backend.read());
  Event e;
  std::vector<RejectReason> why;
  while (ctl.poll(e))
    if (const auto* r = e.get<controller::core::CommandRejected>()) why.push_back(r->reason);
  CHECK(why == std::vector<RejectReason>{RejectReason::kBadStretch, RejectReason::kBadStretch, RejectReason::kBusy});
  CHECK(ctl.snapshot().activity == controller::core::Activity::kStretch);
}

TEST_CASE("carmen robot: a robot without sonar or IR sweeps its laser into place and room grids", "[integration]") {
  const controller::testing::Scene scene = test::test_building();
  const hal::carmen::CarmenLog log = three_passes();
  const hal::RobotConfig robot = hal::carmen::robot_config(log);
  REQUIRE(robot.sonar.count == 0);
  Controller ctl(robot, ControllerOptions{});
  // A robot standing in the corridor whose turret turns as commanded.
  double turret = 0.0;
  ctl.submit(command::set_pose({-4.0, 0.0, 0.0}, "building"));
  ctl.submit(command::add_room_viewpoint("building"));
  int viewpoints = 0, places = 0;
  for (int k = 0; k < 3000 && places == 0; ++k) {
    hal::SensorFrame f = controller::testing::render_frame(scene, robot, {-4.0, 0.0}, turret, true);
    f.encoder_x_m = -4.0;
    f.encoder_turret_rad = hal::wrap_angle_positive(turret);
    f.laser_turret_rad = f.encoder_turret_rad;
    f.timestamp_us = static_cast<std::uint64_t>(k) * robot.period_us;
    const hal::CommandFrame c = ctl.tick(f);
    turret += c.turret_radps * robot.period_s();
    Event e;
    while (ctl.poll(e)) {
      REQUIRE(e.type() != EventType::kSweepFailed);
      if (e.type() == EventType::kViewpointAdded && ++viewpoints == 1)
        ctl.submit(command::teach_place("corridor", "building"));
      places += e.type() == EventType::kPlaceTaught;
    }
  }
  CHECK(viewpoints == 1);
  CHECK(places == 1);
  CHECK(ctl.snapshot().sweep_sonar_readings == 0);
  const auto& g = ctl.map().place(ctl.map().find_place("corridor")).grid;
  CHECK(g.count(controller::grid::CellState::kOccupied) > 100);
}

TEST_CASE("carmen robot: ticks allocate nothing through stretches, recognition and localization on a large room grid", "[integration]") {
  const hal::carmen::CarmenLog log = three_passes();
  Controller ctl(hal::carmen::robot_config(log), log_options());
  std::uint64_t allocations = 0;
  play_until(ctl, log, 0, EventType::kViewpointAdded,
             {command::set_pose(log.scans[0].robot, "building"), command::add_room_stretch("building", 67)}, &allocations);
  play_until(ctl, log, 30, EventType::kPlaceTaught,
             {command::set_pose(log.scans[30].robot, "building"),
              command::teach_place_over("middle", "building", Stretch{11, 5})}, &allocations);
  play_until(ctl, log, 90, EventType::kRecognized, {command::recognize_over(Stretch{11, 5})}, &allocations);
  // Back along the corridor on the room grid: short-term grids registered on it.
  hal::carmen::CarmenBackendOptions noisy;
  noisy.noise = *hal::carmen::odometry_noise_profile("nomad");
  hal::carmen::CarmenBackend backend(log, ctl.robot(), noisy, 67, clock_on(ctl));
  ctl.submit(command::set_pose(log.scans[67].robot));
  std::array<Event, 64> events;
  while (backend.scan() != static_cast<int>(log.scans.size()) - 1) {
    hal::CommandFrame out;
    tick_counting(ctl, backend.read(), &out, events, &allocations);
    backend.write(out);
    backend.advance();
  }
  CHECK(allocations == 0);
  CHECK(ctl.snapshot().registrations_accepted > 3);
}

