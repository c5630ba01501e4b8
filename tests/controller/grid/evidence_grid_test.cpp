#include <catch2/catch.hpp>

#include "controller/grid/evidence_grid.hpp"
#include "hal/rng.hpp"

using magellan::controller::grid::Cell;
using magellan::controller::grid::CellState;
using magellan::controller::grid::EvidenceGrid;
using magellan::controller::grid::EvidenceGridOptions;

TEST_CASE("evidence grid geometry follows the grid-centred frame", "[unit]") {
  EvidenceGrid g;
  REQUIRE(g.width() == 128);
  REQUIRE(g.height() == 128);
  REQUIRE(g.resolution() == Approx(0.1190625));
  REQUIRE(g.count(CellState::kUnknown) == 128 * 128);
  // Cell (64, 64) has its corner on the origin.
  CHECK(g.cell_centre(64, 64).x == Approx(0.5 * 0.1190625));
  CHECK(g.cell_centre(0, 127).x == Approx((0.5 - 64) * 0.1190625));
  CHECK(g.cell_centre(0, 127).y == Approx((127.5 - 64) * 0.1190625));
  for (int cx : {0, 1, 63, 64, 100, 127}) {
    for (int cy : {0, 5, 64, 127}) {
      const auto c = g.world_to_cell(g.cell_centre(cx, cy));
      REQUIRE(c);
      CHECK(*c == Cell{cx, cy});
    }
  }
  CHECK(g.world_to_cell({0.0, 0.0}) == Cell{64, 64});
  CHECK(g.world_to_cell({-1e-9, -1e-9}) == Cell{63, 63});
  CHECK_FALSE(g.world_to_cell({7.63, 0.0}));  // 64 cells = 7.62 m
  CHECK_FALSE(g.world_to_cell({0.0, -7.63}));
  CHECK(g.world_to_cell({7.61, -7.61}) == Cell{127, 0});
}

TEST_CASE("evidence updates add, clamp and can change a cell back", "[unit]") {
  EvidenceGridOptions o;
  o.min_log_odds = -100;
  o.max_log_odds = 150;
  EvidenceGrid g(o);
  g.add(3, 4, 40);
  CHECK(g.log_odds(3, 4) == 40);
  CHECK(g.state(3, 4) == CellState::kOccupied);
  for (int i = 0; i < 20; ++i) g.add(3, 4, 40);
  CHECK(g.log_odds(3, 4) == 150);  // clamped
  // Clamping keeps the cell able to flip: 150 -> below the prior in 4 free updates of -40.
  for (int i = 0; i < 4; ++i) g.add(3, 4, -40);
  CHECK(g.log_odds(3, 4) == -10);
  CHECK(g.state(3, 4) == CellState::kFree);
  for (int i = 0; i < 20; ++i) g.add(3, 4, -40);
  CHECK(g.log_odds(3, 4) == -100);
  g.add(3, 4, 100);
  CHECK(g.state(3, 4) == CellState::kUnknown);  // exactly at the prior again
  CHECK(g.count(CellState::kUnknown) == g.cell_count());
  g.set_log_odds(0, 0, 30000);
  CHECK(g.log_odds(0, 0) == 150);
}

TEST_CASE("a non-zero prior shifts what counts as unknown", "[unit]") {
  EvidenceGridOptions o;
  o.prior_log_odds = -50;  // prior p ~ 0.38
  EvidenceGrid g(o);
  CHECK(g.state(1, 1) == CellState::kUnknown);
  g.add(1, 1, 10);
  CHECK(g.state(1, 1) == CellState::kOccupied);
  g.add(1, 1, -20);
  CHECK(g.state(1, 1) == CellState::kFree);
}

TEST_CASE("clear, copy_from and state hash", "[unit]") {
  EvidenceGrid a, b;
  const auto empty_hash = a.state_hash();
  CHECK(b.state_hash() == empty_hash);
  a.add(10, 20, 60);
  a.add(11, 20, -30);
  CHECK(a.state_hash() != empty_hash);
  REQUIRE(b.copy_from(a));
  CHECK(b.state_hash() == a.state_hash());
  CHECK(b.log_odds(10, 20) == 60);
  CHECK(b.log_odds(11, 20) == -30);
  b.add(11, 20, -1);
  CHECK(b.state_hash() != a.state_hash());
  a.clear();
  CHECK(a.state_hash() == empty_hash);
  EvidenceGridOptions small;
  small.width = 64;
  EvidenceGrid c(small);
  CHECK_FALSE(c.copy_from(b));
  CHECK(c.state_hash() != empty_hash);  // geometry is part of the hash
}

TEST_CASE("the tiled state hash, kept between changes, equals one computed afresh", "[unit]") {
  // A grid whose sides are not whole tiles, so that the edge tiles are narrower.
  EvidenceGridOptions o;
  o.width = 2 * EvidenceGrid::kTile + 5;
  o.height = 3 * EvidenceGrid::kTile + 1;
  EvidenceGrid kept(o);
  std::uint64_t previous = kept.state_hash();
  magellan::hal::Rng rng(7);
  for (int step = 0; step < 400; ++step) {
    const int x = static_cast<int>(rng.next() % static_cast<std::uint64_t>(o.width));
    const int y = static_cast<int>(rng.next() % static_cast<std::uint64_t>(o.height));
    kept.add(x, y, step % 2 == 0 ? 7 : -3);
    const std::uint64_t now = kept.state_hash();
    INFO("step " << step << " cell " << x << "," << y);
    CHECK(now != previous);  // every change reaches the hash, edge tiles' too
    previous = now;
    if (step % 50 == 0) {
      EvidenceGrid fresh(o);
      for (int cy = 0; cy < o.height; ++cy) {
        for (int cx = 0; cx < o.width; ++cx) fresh.set_log_odds(cx, cy, kept.log_odds(cx, cy));
      }
      CHECK(fresh.state_hash() == now);
    }
  }
  // The same values in two cells of one tile, swapped, give another hash.
  EvidenceGrid a(o), b(o);
  a.set_log_odds(1, 0, 5);
  b.set_log_odds(0, 1, 5);
  CHECK(a.state_hash() != b.state_hash());
}

TEST_CASE("invalid grid options are rejected at construction", "[unit]") {
  EvidenceGridOptions o;
  o.width = 0;
  CHECK_THROWS_AS(EvidenceGrid(o), std::invalid_argument);
  o = {};
  o.resolution_m = -1;
  CHECK_THROWS_AS(EvidenceGrid(o), std::invalid_argument);
  o = {};
  o.max_log_odds = 40000;
  CHECK_THROWS_AS(EvidenceGrid(o), std::invalid_argument);
  o = {};
  o.prior_log_odds = 400;
  CHECK_THROWS_AS(EvidenceGrid(o), std::invalid_argument);
}
