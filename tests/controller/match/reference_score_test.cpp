#include <catch2/catch.hpp>

#include "controller/match/cell_mapping.hpp"
#include "controller/match/reference_score.hpp"
#include "hal/rng.hpp"
#include "tests/support/match_test_scenes.hpp"

using namespace magellan;
using controller::grid::CellState;
using controller::grid::EvidenceGrid;
using controller::grid::EvidenceGridOptions;
using controller::match::CellTransform;
using controller::match::Metric;
using controller::match::reference_score;

namespace {

// Random ternary grid: about a third of the cells each state.
void fill_random(EvidenceGrid& g, hal::Rng& rng) {
  for (int y = 0; y < g.height(); ++y)
    for (int x = 0; x < g.width(); ++x)
      g.set_log_odds(x, y, static_cast<int>(rng.below(3)) * 40 - 40);
}

int known(const EvidenceGrid& g) { return g.cell_count() - g.count(CellState::kUnknown); }

}  // namespace

TEST_CASE("reference score of a grid against itself", "[unit]") {
  hal::Rng rng(3);
  EvidenceGrid g;
  fill_random(g, rng);
  CHECK(reference_score(g, g, {}, Metric::kThreeState) == g.cell_count());
  CHECK(reference_score(g, g, {}, Metric::kKnownOnly) == known(g));
}

TEST_CASE("unknown cells never score in the localization metric", "[unit]") {
  hal::Rng rng(4);
  EvidenceGrid stored, rec;
  fill_random(stored, rng);
  rec.copy_from(stored);
  const int full3 = reference_score(rec, stored, {}, Metric::kThreeState);
  const int fullk = reference_score(rec, stored, {}, Metric::kKnownOnly);
  // Erase a block of the recognition grid: the known cells there stop matching.
  int erased_known = 0, erased = 0;
  for (int y = 30; y < 50; ++y) {
    for (int x = 70; x < 100; ++x) {
      erased_known += stored.state(x, y) != CellState::kUnknown;
      ++erased;
      rec.set_log_odds(x, y, 0);
    }
  }
  CHECK(reference_score(rec, stored, {}, Metric::kKnownOnly) == fullk - erased_known);
  CHECK(reference_score(rec, stored, {}, Metric::kThreeState) == full3 - erased_known);
  // Erase it in the stored grid too: both-unknown scores for the paper's metric only, so the
  // three-state score gets the erased known cells back and the localization score does not.
  for (int y = 30; y < 50; ++y)
    for (int x = 70; x < 100; ++x) stored.set_log_odds(x, y, 0);
  CHECK(erased_known > erased / 2);
  CHECK(reference_score(rec, stored, {}, Metric::kKnownOnly) == fullk - erased_known);
  CHECK(reference_score(rec, stored, {}, Metric::kThreeState) == full3);
  // Against an all-unknown stored grid the localization score is 0 at any transform.
  EvidenceGrid blank;
  for (int i = 0; i < 20; ++i) {
    const CellTransform t{rng.uniform(-30, 30), rng.uniform(-30, 30), rng.uniform(-3.2, 3.2)};
    REQUIRE(reference_score(rec, blank, t, Metric::kKnownOnly) == 0);
    REQUIRE(reference_score(blank, rec, t, Metric::kKnownOnly) == 0);
  }
}

TEST_CASE("reference score follows the transform convention", "[unit]") {
  hal::Rng rng(5);
  EvidenceGrid stored;
  fill_random(stored, rng);
  const double res = stored.resolution();
  SECTION("integer translation") {
    // rec seen from a frame at (5, -3) cells of the stored frame: T = (5, -3, 0).
    EvidenceGrid rec;
    controller::testing::resample(stored, {5 * res, -3 * res, 0.0}, rec);
    int expected = 0;
    for (int y = 0; y < 128; ++y) {
      for (int x = 0; x < 128; ++x) {
        const bool covered = rec.contains(x - 5, y + 3);
        expected += covered || stored.state(x, y) == CellState::kUnknown ? 1 : 0;
      }
    }
    CHECK(reference_score(rec, stored, {5, -3, 0}, Metric::kThreeState) == expected);
    CHECK(reference_score(rec, stored, {-5, 3, 0}, Metric::kThreeState) < expected / 2);
  }
  SECTION("quarter turn") {
    EvidenceGrid rec;
    controller::testing::resample(stored, {0.0, 0.0, hal::kPi / 2}, rec);
    CHECK(reference_score(rec, stored, {0, 0, hal::kPi / 2}, Metric::kThreeState) == 128 * 128);
    CHECK(reference_score(rec, stored, {0, 0, -hal::kPi / 2}, Metric::kThreeState) < 128 * 128 / 2);
  }
  SECTION("grids of different sizes") {
    EvidenceGridOptions o;
    o.width = 64;
    o.height = 40;
    EvidenceGrid small(o);
    controller::testing::resample(stored, {2 * res, 1 * res, 0.0}, small);
    // Every known stored cell under the small grid matches; every stored cell outside it
    // scores when unknown.
    const int score = reference_score(small, stored, {2, 1, 0}, Metric::kKnownOnly);
    CHECK(score == known(small));
  }
}

TEST_CASE("the known-only score of a small grid on a large one equals the sum over every cell", "[unit]") {
  // The footprint the score loops over (match::footprint) leaves out only cells that score 0.
  hal::Rng rng(9);
  EvidenceGrid rec;
  EvidenceGridOptions big;
  big.width = 410;
  big.height = 300;
  EvidenceGrid stored(big);
  fill_random(rec, rng);
  fill_random(stored, rng);
  for (int trial = 0; trial < 40; ++trial) {
    const CellTransform t{rng.uniform(-260.0, 260.0), rng.uniform(-200.0, 200.0), rng.uniform(-4.0, 4.0)};
    int full = 0;
    const controller::match::Rotation rot(t.theta);
    for (int jy = 0; jy < stored.height(); ++jy)
      for (int jx = 0; jx < stored.width(); ++jx) {
        int sx = 0, sy = 0;
        const double u = jx + 0.5 - 0.5 * stored.width() - t.x, v = jy + 0.5 - 0.5 * stored.height() - t.y;
        const CellState r = controller::match::source_cell(rot, u, v, rec.width(), rec.height(), sx, sy)
                                ? rec.state(sx, sy)
                                : CellState::kUnknown;
        full += controller::match::cell_score(r, stored.state(jx, jy), Metric::kKnownOnly);
      }
    CHECK(reference_score(rec, stored, t, Metric::kKnownOnly) == full);
  }
}
