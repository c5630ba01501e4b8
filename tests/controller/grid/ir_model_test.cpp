#include <catch2/catch.hpp>

#include "controller/grid/ir_model.hpp"
#include "hal/io/robot_config_file.hpp"
#include "hal/robot_config.hpp"

using namespace magellan;
using controller::grid::CellState;
using controller::grid::EvidenceGrid;
using controller::grid::IrModel;

namespace {
int at(const EvidenceGrid& g, hal::Vec2 p) {
  const auto c = g.world_to_cell(p);
  REQUIRE(c);
  return g.log_odds(c->x, c->y);
}
}  // namespace

TEST_CASE("an IR echo: free along the short beam, occupied at the range", "[unit]") {
  const hal::RobotConfig robot = hal::io::default_robot_config();
  const IrModel model({}, robot.ir);
  EvidenceGrid g;
  const hal::Pose2 s{0.01, 0.02, 0.0};
  REQUIRE(model.fuse(g, s, 0.45) >= 4);
  CHECK(at(g, {0.46, 0.02}) == model.options().occupied_log_odds);
  CHECK(at(g, {0.06, 0.02}) == model.options().free_log_odds);
  CHECK(at(g, {0.2, 0.02}) == model.options().free_log_odds);
  CHECK(at(g, {0.7, 0.02}) == 0);
  CHECK(at(g, {0.2, 0.4}) == 0);
  // A 5 deg beam at 0.45 m is 4 cm wide: one or two cells on the arc.
  CHECK(g.count(CellState::kOccupied) >= 1);
  CHECK(g.count(CellState::kOccupied) <= 2);
  CHECK(g.count(CellState::kFree) == 3);
}

TEST_CASE("an IR reading at max range clears the beam and nothing beyond", "[unit]") {
  const hal::RobotConfig robot = hal::io::default_robot_config();
  const IrModel model({}, robot.ir);
  EvidenceGrid g;
  const hal::Pose2 s{0.0, 0.0, hal::deg_to_rad(90.0)};
  REQUIRE(model.fuse(g, s, robot.ir.max_range_m) > 0);
  CHECK(g.count(CellState::kOccupied) == 0);
  CHECK(at(g, {0.01, 0.55}) < 0);
  CHECK(at(g, {0.01, 0.75}) == 0);
  controller::grid::IrModelOptions off;
  off.clear_on_no_echo = false;
  const IrModel quiet(off, robot.ir);
  EvidenceGrid h;
  CHECK(quiet.fuse(h, s, robot.ir.max_range_m) == 0);
  CHECK(h.count(CellState::kUnknown) == h.cell_count());
}
