#include <catch2/catch.hpp>

#include <cmath>

#include "controller/grid/sonar_model.hpp"
#include "hal/io/robot_config_file.hpp"
#include "hal/robot_config.hpp"

using namespace magellan;
using controller::grid::CellState;
using controller::grid::EvidenceGrid;
using controller::grid::SonarModel;
using controller::grid::SonarModelOptions;

namespace {

struct Polar {
  double r;
  double angle;  // off the beam axis, rad
};
Polar polar(const EvidenceGrid& g, int cx, int cy, const hal::Pose2& s) {
  const hal::Vec2 d = g.cell_centre(cx, cy) - s.translation();
  return {d.norm(), std::abs(hal::wrap_angle(std::atan2(d.y, d.x) - s.theta))};
}
int at(const EvidenceGrid& g, hal::Vec2 p) {
  const auto c = g.world_to_cell(p);
  REQUIRE(c);
  return g.log_odds(c->x, c->y);
}

}  // namespace

TEST_CASE("one sonar reading: occupied arc, free cone, nothing else", "[unit]") {
  const hal::RobotConfig robot = hal::io::default_robot_config();
  const SonarModel model({}, robot.sonar);
  EvidenceGrid g;
  const hal::Pose2 s{0.05, -0.02, hal::deg_to_rad(30.0)};
  const double range = 3.0;
  REQUIRE(model.fuse(g, s, range) > 100);
  const double half = 0.5 * robot.sonar.cone_rad;
  const double res = g.resolution();
  int occupied = 0, free = 0;
  for (int cy = 0; cy < g.height(); ++cy) {
    for (int cx = 0; cx < g.width(); ++cx) {
      const Polar p = polar(g, cx, cy, s);
      const CellState st = g.state(cx, cy);
      if (p.angle > half || p.r > range + 0.75 * res) {
        INFO("cell " << cx << "," << cy << " r " << p.r << " angle " << p.angle);
        REQUIRE(st == CellState::kUnknown);
      }
      if (st == CellState::kOccupied) {
        ++occupied;
        CHECK(std::abs(p.r - range) <= 0.75 * res);
      }
      if (st == CellState::kFree) {
        ++free;
        CHECK(p.r < range);
      }
    }
  }
  // The arc spans about range * cone / res cells; the cone interior far more.
  CHECK(occupied >= 8);
  CHECK(free > 5 * occupied);
  auto along = [&](double r, double off_deg) {
    return s.translation() + hal::unit(s.theta + hal::deg_to_rad(off_deg)) * r;
  };
  CHECK(at(g, along(range, 0.0)) > 0);
  CHECK(at(g, along(range, 8.0)) > 0);
  CHECK(at(g, along(1.5, 0.0)) < 0);
  CHECK(at(g, along(0.6, 5.0)) < 0);
  CHECK(at(g, along(range + 0.5, 0.0)) == 0);
  CHECK(at(g, along(1.5, 20.0)) == 0);
  // Weighted by angle: the axis gets more evidence than near the cone's edge.
  CHECK(at(g, along(range, 0.0)) > at(g, along(range, 9.0)));
  CHECK(at(g, along(1.5, 0.0)) < at(g, along(1.5, 9.0)));
}

TEST_CASE("sonar evidence weakens with range", "[unit]") {
  const hal::RobotConfig robot = hal::io::default_robot_config();
  const SonarModel model({}, robot.sonar);
  EvidenceGrid near_grid, far_grid;
  const hal::Pose2 s{0.0, 0.0, 0.0};
  model.fuse(near_grid, s, 1.0);
  model.fuse(far_grid, s, 5.0);
  CHECK(at(near_grid, {1.0, 0.01}) > at(far_grid, {5.0, 0.01}));
  CHECK(at(far_grid, {5.0, 0.01}) > 0);
  CHECK(at(near_grid, {0.5, 0.01}) <= at(far_grid, {0.5, 0.01}));  // both free, near not weaker
  CHECK(at(far_grid, {4.0, 0.01}) > at(far_grid, {0.5, 0.01}));    // free evidence fades too
  CHECK(at(far_grid, {4.0, 0.01}) < 0);
}

TEST_CASE("contradicting sonar readings move a cell back across the prior", "[unit]") {
  const hal::RobotConfig robot = hal::io::default_robot_config();
  const SonarModel model({}, robot.sonar);
  EvidenceGrid g;
  const hal::Pose2 s{0.0, 0.0, hal::deg_to_rad(-45.0)};
  const hal::Vec2 cell = s.translation() + hal::unit(s.theta) * 2.0;
  model.fuse(g, s, 2.0);
  REQUIRE(at(g, cell) > 0);
  int flips = 0;
  for (int i = 0; i < 10 && at(g, cell) > 0; ++i, ++flips) model.fuse(g, s, 4.0);  // seen through
  CHECK(at(g, cell) < 0);
  CHECK(flips >= 2);
  for (int i = 0; i < 10 && at(g, cell) < 0; ++i) model.fuse(g, s, 2.0);
  CHECK(at(g, cell) > 0);
}

TEST_CASE("sonar evidence is clamped", "[unit]") {
  const hal::RobotConfig robot = hal::io::default_robot_config();
  const SonarModel model({}, robot.sonar);
  EvidenceGrid g;
  const hal::Pose2 s{0.0, 0.0, 0.0};
  for (int i = 0; i < 200; ++i) model.fuse(g, s, 2.0);
  CHECK(at(g, {2.0, 0.0}) == g.options().max_log_odds);
  CHECK(at(g, {1.0, 0.0}) == g.options().min_log_odds);
  for (int cy = 0; cy < g.height(); ++cy) {
    for (int cx = 0; cx < g.width(); ++cx) {
      REQUIRE(g.log_odds(cx, cy) <= g.options().max_log_odds);
      REQUIRE(g.log_odds(cx, cy) >= g.options().min_log_odds);
    }
  }
}

TEST_CASE("a max-range sonar reading adds free evidence only, up to the limit", "[unit]") {
  const hal::RobotConfig robot = hal::io::default_robot_config();
  SonarModelOptions o;
  o.no_echo_free_range_m = 2.5;
  const SonarModel model(o, robot.sonar);
  EvidenceGrid g;
  const hal::Pose2 s{0.2, 0.3, hal::deg_to_rad(100.0)};
  REQUIRE(model.fuse(g, s, robot.sonar.max_range_m) > 20);
  CHECK(g.count(CellState::kOccupied) == 0);
  CHECK(g.count(CellState::kFree) > 20);
  for (int cy = 0; cy < g.height(); ++cy) {
    for (int cx = 0; cx < g.width(); ++cx) {
      if (g.state(cx, cy) == CellState::kFree) REQUIRE(polar(g, cx, cy, s).r <= 2.5);
    }
  }
  CHECK(at(g, s.translation() + hal::unit(s.theta) * 2.0) < 0);
  CHECK(at(g, s.translation() + hal::unit(s.theta) * 3.0) == 0);
}

TEST_CASE("a sonar echo shorter than the min range reads as the min range", "[unit]") {
  const hal::RobotConfig robot = hal::io::default_robot_config();
  const SonarModel model({}, robot.sonar);
  EvidenceGrid a, b;
  const hal::Pose2 s{0.0, 0.0, 0.0};
  model.fuse(a, s, 0.01);
  model.fuse(b, s, robot.sonar.min_range_m);
  CHECK(a.state_hash() == b.state_hash());
  CHECK(a.count(CellState::kOccupied) > 0);
  CHECK(model.fuse(a, s, std::nan("")) == 0);
  CHECK(model.fuse(a, s, -1.0) == 0);
}
