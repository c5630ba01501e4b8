#include <catch2/catch.hpp>

#include <algorithm>

#include "controller/grid/sensor_fuser.hpp"
#include "hal/io/robot_config_file.hpp"
#include "tests/support/match_test_scenes.hpp"

using namespace magellan;
using controller::grid::CellState;
using controller::grid::EvidenceGrid;
using controller::grid::SensorFuser;
using controller::grid::SensorFuserOptions;
using controller::testing::Scene;

namespace {

double wall_distance(const Scene& s, hal::Vec2 p) {
  double d = 1e9;
  for (const hal::Segment& w : s.walls) d = std::min(d, hal::distance_point_segment(p, w));
  return d;
}

// Fraction of occupied cells of g (frame at grid_world) within `tol` of a wall.
double occupied_near_walls(const EvidenceGrid& g, const Scene& s, const hal::Pose2& grid_world,
                           double tol, int& occupied) {
  int near = 0;
  occupied = 0;
  for (int cy = 0; cy < g.height(); ++cy) {
    for (int cx = 0; cx < g.width(); ++cx) {
      if (g.state(cx, cy) != CellState::kOccupied) continue;
      ++occupied;
      near += wall_distance(s, grid_world.apply(g.cell_centre(cx, cy))) <= tol ? 1 : 0;
    }
  }
  return occupied ? double(near) / occupied : 0.0;
}

}  // namespace

TEST_CASE("laser scans fused at the turret heading land on the walls", "[unit]") {
  const hal::RobotConfig robot = hal::io::default_robot_config();
  SensorFuserOptions o;
  o.use_sonar = o.use_ir = false;
  const SensorFuser fuser(o, robot);
  const Scene room = controller::testing::box_room(6.0, 4.0);
  const hal::Pose2 grid_world{0.4, -0.3, hal::deg_to_rad(25.0)};  // grid built here
  EvidenceGrid g;
  for (int l = 0; l < 36; ++l) {
    const double turret_world = hal::deg_to_rad(10.0 * l + 3.0);
    hal::SensorFrame f =
        controller::testing::render_frame(room, robot, {0.4, -0.3}, turret_world, true);
    // The turret kept turning after the scan: the frame's turret is 0.3 rad further on.
    f.encoder_turret_rad = f.laser_turret_rad + 0.3;
    const auto n = fuser.fuse(g, {0.0, 0.0, turret_world - grid_world.theta + 0.3}, f);
    REQUIRE(n.laser == robot.laser.rays);
    REQUIRE(n.sonar == 0);
  }
  int occupied = 0;
  CHECK(occupied_near_walls(g, room, grid_world, 0.7072 * g.resolution() + 1e-6, occupied) == 1.0);
  CHECK(occupied > 100);  // the walls are 20 m long; the laser reaches all of them
  // The robot's surroundings are free.
  CHECK(g.state(64, 64) == CellState::kFree);
  CHECK(g.state(64 + 8, 64) == CellState::kFree);
}

TEST_CASE("a full sweep makes walls occupied, the room free, the outside unknown", "[unit]") {
  const hal::RobotConfig robot = hal::io::default_robot_config();
  const SensorFuser fuser({}, robot);
  const Scene room = controller::testing::box_room(5.0, 3.6);
  const hal::Pose2 robot_world{-0.6, 0.4, hal::deg_to_rad(-70.0)};
  EvidenceGrid g;
  controller::testing::sweep(g, fuser, robot, room, robot_world, robot_world);
  int occupied = 0;
  CHECK(occupied_near_walls(g, room, robot_world, 3.0 * g.resolution(), occupied) > 0.95);
  CHECK(occupied > 80);
  int inside_free = 0, inside = 0, outside_known = 0;
  for (int cy = 0; cy < g.height(); ++cy) {
    for (int cx = 0; cx < g.width(); ++cx) {
      const hal::Vec2 p = robot_world.apply(g.cell_centre(cx, cy));
      const double d = wall_distance(room, p);
      const bool in = std::abs(p.x) < 2.5 && std::abs(p.y) < 1.8;
      if (in && d > 0.3) {
        ++inside;
        inside_free += g.state(cx, cy) == CellState::kFree ? 1 : 0;
      }
      if (!in && d > 3.0 * g.resolution()) outside_known += g.state(cx, cy) != CellState::kUnknown;
    }
  }
  CHECK(double(inside_free) / inside > 0.97);
  CHECK(outside_known == 0);
}

TEST_CASE("only fresh readings are fused", "[unit]") {
  const hal::RobotConfig robot = hal::io::default_robot_config();
  const SensorFuser fuser({}, robot);
  const Scene room = controller::testing::box_room(4.0, 4.0);
  hal::SensorFrame f = controller::testing::render_frame(room, robot, {0.0, 0.0}, 0.0, false);
  f.sonar_fresh = 0b101;
  f.ir_fresh = 0;
  EvidenceGrid g;
  const auto n = fuser.fuse(g, {0.0, 0.0, 0.0}, f);
  CHECK(n.sonar == 2);
  CHECK(n.ir == 0);
  CHECK(n.laser == 0);
  CHECK(n.cells > 0);
  // Sonar 0 looks along +x, sonar 2 at 45 deg; nothing was fused behind the robot.
  CHECK(g.state(64 - 8, 64) == CellState::kUnknown);
  CHECK(g.state(64 + 8, 64) == CellState::kFree);
}
