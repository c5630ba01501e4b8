#include <catch2/catch.hpp>

#include <cmath>

#include "controller/grid/sonar_gate.hpp"
#include "hal/io/robot_config_file.hpp"
#include "hal/robot_config.hpp"

using namespace magellan;
using controller::grid::CellState;
using controller::grid::EvidenceGrid;
using controller::grid::SonarGate;
using controller::grid::SonarGateOptions;
using controller::grid::SonarModel;

namespace {

// A laser fan from the centre: rays every 0.5 deg over [from, to] deg hitting at `range`.
void laser_fan(SonarGate& g, double from_deg, double to_deg, double range) {
  for (double a = from_deg; a <= to_deg + 1e-9; a += 0.5)
    g.add_laser({0.0, 0.0, hal::deg_to_rad(a)}, range, true);
}

}  // namespace

TEST_CASE("a sonar range beyond the laser's nearest surface in its cone is dropped", "[unit]") {
  const hal::RobotConfig robot = hal::io::default_robot_config();
  const double half_cone = 0.5 * robot.sonar.cone_rad;
  SonarGate gate({}, 16);
  gate.begin({0.0, 0.0});
  laser_fan(gate, -40.0, 40.0, 2.0);  // a wall 2 m ahead
  const hal::Pose2 ahead{0.2, 0.0, 0.0};  // transducer on the ring, looking at the wall
  CHECK(gate.passes(ahead, 1.8, half_cone));        // the wall itself: 2.0 m from the centre
  CHECK(gate.passes(ahead, 2.0, half_cone));        // within the 0.3 m tolerance
  CHECK_FALSE(gate.passes(ahead, 2.3, half_cone));  // 2.5 m: beyond the wall
  CHECK_FALSE(gate.passes(ahead, 4.0, half_cone));
  // Looking away from the wall, where the laser saw nothing: anything passes.
  CHECK(gate.passes({-0.2, 0.0, hal::kPi}, 4.0, half_cone));
  // A laser return only at the cone's edge still counts; one just outside it does not.
  SonarGate edge({}, 4);
  edge.begin({0.0, 0.0});
  const double e = hal::rad_to_deg(half_cone);
  laser_fan(edge, 90.0 + e - 1.0, 90.0 + e - 1.0, 1.0);
  CHECK_FALSE(edge.passes({0.0, 0.2, hal::kPi / 2}, 3.0, half_cone));
  SonarGate outside({}, 4);
  outside.begin({0.0, 0.0});
  laser_fan(outside, 90.0 + e + 2.0, 90.0 + e + 2.0, 1.0);
  CHECK(outside.passes({0.0, 0.2, hal::kPi / 2}, 3.0, half_cone));
  // Disabled, nothing is dropped.
  SonarGateOptions off;
  off.enabled = false;
  SonarGate open(off, 4);
  open.begin({0.0, 0.0});
  laser_fan(open, -40.0, 40.0, 2.0);
  CHECK(open.passes(ahead, 4.0, half_cone));
}

TEST_CASE("held sonar readings are fused after the laser, the contradicted ones dropped",
          "[unit]") {
  const hal::RobotConfig robot = hal::io::default_robot_config();
  const SonarModel model({}, robot.sonar);
  SonarGate gate({}, 3);
  gate.begin({0.0, 0.0});
  const hal::Pose2 ahead{0.2, 0.0, 0.0};
  CHECK(gate.hold_sonar(ahead, 1.8));                        // the wall: fused
  CHECK(gate.hold_sonar(ahead, 3.8));                        // an echo from beyond it: dropped
  CHECK(gate.hold_sonar(ahead, robot.sonar.max_range_m));    // no echo: fused (clears only)
  CHECK_FALSE(gate.hold_sonar(ahead, 1.0));                  // full
  CHECK(gate.held() == 3);
  laser_fan(gate, -40.0, 40.0, 2.0);
  EvidenceGrid grid, expected;
  const auto n = gate.fuse(grid, model);
  CHECK(n.fused == 2);
  CHECK(n.dropped == 1);
  CHECK(gate.held() == 0);
  model.fuse(expected, ahead, 1.8);
  model.fuse(expected, ahead, robot.sonar.max_range_m);
  int differ = 0, occupied_far = 0;
  for (int y = 0; y < grid.height(); ++y)
    for (int x = 0; x < grid.width(); ++x) {
      differ += grid.log_odds(x, y) != expected.log_odds(x, y);
      const hal::Vec2 c = grid.cell_centre(x, y);
      occupied_far += c.x > 3.0 && grid.state(x, y) == CellState::kOccupied;
    }
  CHECK(differ == 0);
  CHECK(occupied_far == 0);  // no arc beyond the wall
  // A ray at max range is no surface: it gates nothing.
  SonarGate blind({}, 1);
  blind.begin({0.0, 0.0});
  for (double a = -40.0; a <= 40.0; a += 0.5) blind.add_laser({0.0, 0.0, hal::deg_to_rad(a)}, 8.0, false);
  CHECK(blind.passes(ahead, 3.8, 0.5 * robot.sonar.cone_rad));
}
