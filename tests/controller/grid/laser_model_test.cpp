#include <catch2/catch.hpp>

#include <cmath>
#include <cstdlib>
#include <vector>

#include "controller/grid/cell_ray.hpp"
#include "controller/grid/laser_model.hpp"
#include "hal/io/robot_config_file.hpp"
#include "hal/rng.hpp"
#include "hal/robot_config.hpp"

using namespace magellan;
using controller::grid::Cell;
using controller::grid::CellState;
using controller::grid::EvidenceGrid;
using controller::grid::LaserModel;

TEST_CASE("cell traversal visits a 4-connected path from start to end cell", "[unit]") {
  EvidenceGrid g;
  hal::Rng rng(7);
  for (int trial = 0; trial < 2000; ++trial) {
    const hal::Vec2 a{rng.uniform(-7.0, 7.0), rng.uniform(-7.0, 7.0)};
    const hal::Vec2 b{rng.uniform(-7.0, 7.0), rng.uniform(-7.0, 7.0)};
    std::vector<Cell> cells;
    int lasts = 0;
    controller::grid::trace_cells(g, a, b, [&](Cell c, bool last) {
      cells.push_back(c);
      lasts += last ? 1 : 0;
    });
    REQUIRE(cells.size() >= 1);
    REQUIRE(lasts == 1);
    REQUIRE(cells.front() == *g.world_to_cell(a));
    REQUIRE(cells.back() == *g.world_to_cell(b));
    for (std::size_t i = 1; i < cells.size(); ++i)
      REQUIRE(std::abs(cells[i].x - cells[i - 1].x) + std::abs(cells[i].y - cells[i - 1].y) == 1);
    // Every visited cell is one the segment passes within half a cell diagonal of.
    const hal::Segment seg{a, b};
    for (const Cell& c : cells)
      REQUIRE(hal::distance_point_segment(g.cell_centre(c.x, c.y), seg) <= 0.7072 * g.resolution());
  }
}

TEST_CASE("a laser return: free along the ray, occupied in the hit cell only", "[unit]") {
  const hal::RobotConfig robot = hal::io::default_robot_config();
  const LaserModel model({}, robot.laser);
  EvidenceGrid g;
  const hal::Pose2 ray{0.03, 0.02, hal::deg_to_rad(30.0)};
  const double range = 3.0;
  const int changed = model.fuse(g, ray, range);
  REQUIRE(changed > 20);
  const hal::Vec2 end = ray.translation() + hal::unit(ray.theta) * range;
  const Cell hit = *g.world_to_cell(end);
  CHECK(g.log_odds(hit.x, hit.y) == model.options().occupied_log_odds);
  CHECK(g.count(CellState::kOccupied) == 1);
  CHECK(g.count(CellState::kFree) == changed - 1);
  const hal::Segment seg{ray.translation(), end};
  for (int cy = 0; cy < g.height(); ++cy) {
    for (int cx = 0; cx < g.width(); ++cx) {
      if (g.state(cx, cy) == CellState::kFree) {
        REQUIRE(g.log_odds(cx, cy) == model.options().free_log_odds);
        REQUIRE(hal::distance_point_segment(g.cell_centre(cx, cy), seg) <= 0.7072 * g.resolution());
      }
    }
  }
  const auto beyond = g.world_to_cell(ray.translation() + hal::unit(ray.theta) * (range + 0.3));
  CHECK(g.state(beyond->x, beyond->y) == CellState::kUnknown);
}

TEST_CASE("a laser ray without return clears only up to its limit", "[unit]") {
  const hal::RobotConfig robot = hal::io::default_robot_config();
  const LaserModel model({}, robot.laser);
  EvidenceGrid g;
  const hal::Pose2 ray{0.0, 0.0, hal::deg_to_rad(-120.0)};
  REQUIRE(model.fuse(g, ray, robot.laser.max_range_m) > 0);
  CHECK(g.count(CellState::kOccupied) == 0);
  const double limit = model.options().no_return_free_range_m;
  for (int cy = 0; cy < g.height(); ++cy)
    for (int cx = 0; cx < g.width(); ++cx)
      if (g.state(cx, cy) == CellState::kFree)
        REQUIRE(g.cell_centre(cx, cy).norm() <= limit + g.resolution());
  const auto far = g.world_to_cell(hal::unit(ray.theta) * (limit + 0.5));
  CHECK(g.state(far->x, far->y) == CellState::kUnknown);
  // Below the min range the reading is ignored.
  CHECK(model.fuse(g, ray, 0.5 * robot.laser.min_range_m) == 0);
}
