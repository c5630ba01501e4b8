#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <memory>

#include "controller/base/units.hpp"
#include "controller/match/global_search.hpp"
#include "controller/match/reference_score.hpp"
#include "hal/io/robot_config_file.hpp"
#include "tests/support/match_test_scenes.hpp"

using namespace magellan;
using controller::grid::EvidenceGrid;
using controller::grid::EvidenceGridOptions;
using controller::grid::SensorFuser;
using controller::match::GlobalSearch;
using controller::match::GlobalSearchOptions;
using controller::match::MatchResult;
using controller::match::Metric;
using controller::match::PooledGrid;
using controller::match::RotatedGridSet;
using controller::match::SearchStatus;

namespace {

constexpr double kRes = controller::base::kPaperCell_m;

MatchResult run(GlobalSearch& s, const RotatedGridSet& rec, const PooledGrid& stored, Metric m,
                std::int64_t budget) {
  REQUIRE(s.start(rec, stored, m));
  int calls = 0;
  while (s.step(budget) != SearchStatus::kDone) REQUIRE(++calls < 10000000);
  return s.result();
}

double angle_error(double a, double b) { return std::abs(hal::wrap_angle(a - b)); }

struct Place {
  explicit Place(const EvidenceGridOptions& o = {}) : grid(o) {}
  controller::testing::Scene scene;
  EvidenceGrid grid;
};

void sweep_place(Place& p, hal::Rng& rng, const hal::Pose2& at = {}) {
  const hal::RobotConfig robot = hal::io::default_robot_config();
  const SensorFuser fuser({}, robot);
  if (p.scene.walls.empty()) p.scene = controller::testing::random_room(rng);
  controller::testing::sweep(p.grid, fuser, robot, p.scene, at, at);
}

// A place swept in a new random room at its centre, and the same room swept again from `at`.
Place taught_place(const EvidenceGridOptions& o, hal::Rng& rng) {
  Place p(o);
  sweep_place(p, rng);
  return p;
}

Place revisit(const Place& taught, hal::Rng& rng, const hal::Pose2& at) {
  Place p(taught.grid.options());
  p.scene = taught.scene;
  sweep_place(p, rng, at);
  return p;
}

}  // namespace

TEST_CASE("branch and bound finds the exact lattice best and runner-up", "[integration]") {
  // Small enough to score every lattice transform: 64 x 64 grids, 72 angles, +-3 cells.
  hal::Rng rng(31);
  EvidenceGridOptions small;
  small.width = small.height = 64;
  for (int trial = 0; trial < 6; ++trial) {
    const Place stored = taught_place(small, rng);
    const Place rec = revisit(stored, rng, {rng.uniform(-0.3, 0.3), rng.uniform(-0.3, 0.3), rng.uniform(-3.1, 3.1)});
    RotatedGridSet set({72}, 64, 64);
    REQUIRE(set.prepare(rec.grid));
    GlobalSearchOptions o;
    o.window_cells = 3;
    o.refine = false;
    o.distinct_offset_cells = trial % 2 == 0 ? 0 : 2;
    PooledGrid pooled({GlobalSearch::required_block(3)}, 64, 64);
    REQUIRE(pooled.prepare(stored.grid));
    GlobalSearch search(o, 72);
    for (const Metric m : {Metric::kThreeState, Metric::kKnownOnly}) {
      const MatchResult r = run(search, set, pooled, m, 1 << 30);
      REQUIRE(r.valid);
      const int bk = set.nearest_index(r.transform.theta);
      const int bx = int(r.transform.x), by = int(r.transform.y);
      int best = -1, runner = -1, all = 0;
      for (int k = 0; k < 72; ++k) {
        for (int x = -3; x <= 3; ++x) {
          for (int y = -3; y <= 3; ++y, ++all) {
            const int s = controller::match::fast_score(set, k, pooled, 0, x, y, m);
            best = std::max(best, s);
            const int dk = std::min(std::abs(k - bk), 72 - std::abs(k - bk));
            const bool distinct = dk >= 3 || (o.distinct_offset_cells > 0 &&
                                              (std::abs(x - bx) >= 2 || std::abs(y - by) >= 2));
            if (distinct) runner = std::max(runner, s);
          }
        }
      }
      CHECK(r.score == best);
      CHECK(controller::match::fast_score(set, bk, pooled, 0, bx, by, m) == best);
      CHECK(r.runner_up_score == runner);
      CHECK(r.margin == best - runner);
      CHECK(r.evaluations < all);  // pruning, not enumeration
    }
  }
}

TEST_CASE("global search recovers a grid rotated and translated by a known transform",
          "[integration]") {
  hal::Rng rng(32);
  RotatedGridSet set({360}, 128, 128);
  PooledGrid pooled({GlobalSearch::required_block(5)}, 128, 128);
  GlobalSearch search(GlobalSearchOptions{}, 360);
  for (int trial = 0; trial < 8; ++trial) {
    Place stored;
    sweep_place(stored, rng);
    REQUIRE(pooled.prepare(stored.grid));
    const hal::Pose2 t{rng.uniform(-0.5, 0.5), rng.uniform(-0.5, 0.5),
                       rng.uniform(-hal::kPi, hal::kPi)};
    EvidenceGrid rec;
    controller::testing::resample(stored.grid, t, rec);
    REQUIRE(set.prepare(rec));
    const MatchResult r = run(search, set, pooled, Metric::kThreeState, 1 << 30);
    INFO("trial " << trial << " truth " << t.x << "," << t.y << "," << hal::rad_to_deg(t.theta)
                  << " found " << r.pose.x << "," << r.pose.y << ","
                  << hal::rad_to_deg(r.pose.theta) << " score " << r.score << " runner-up "
                  << r.runner_up_score << " evals " << r.evaluations);
    REQUIRE(r.valid);
    CHECK(std::abs(r.pose.x - t.x) <= kRes);
    CHECK(std::abs(r.pose.y - t.y) <= kRes);
    CHECK(angle_error(r.pose.theta, t.theta) <= hal::deg_to_rad(1.0));
    CHECK(r.score >= search.lattice_score());
    CHECK(r.score ==
          controller::match::reference_score(rec, stored.grid, r.transform, Metric::kThreeState));
    CHECK(r.has_runner_up);
    CHECK(r.margin > 0);
    CHECK(r.evaluations < 360 * 121 / 4);
  }
}

TEST_CASE("global search recognizes a place swept again from another pose", "[integration]") {
  hal::Rng rng(33);
  RotatedGridSet set({360}, 128, 128);
  PooledGrid pooled({GlobalSearch::required_block(5)}, 128, 128);
  GlobalSearch search(GlobalSearchOptions{}, 360);
  for (int trial = 0; trial < 6; ++trial) {
    Place stored, rec;
    sweep_place(stored, rng);
    rec.scene = stored.scene;
    const hal::Pose2 at{rng.uniform(-0.4, 0.4), rng.uniform(-0.4, 0.4),
                        rng.uniform(-hal::kPi, hal::kPi)};
    sweep_place(rec, rng, at);
    REQUIRE(pooled.prepare(stored.grid));
    REQUIRE(set.prepare(rec.grid));
    const MatchResult r = run(search, set, pooled, Metric::kThreeState, 1 << 30);
    INFO("trial " << trial << " truth " << at.x << "," << at.y << "," << hal::rad_to_deg(at.theta)
                  << " found " << r.pose.x << "," << r.pose.y << ","
                  << hal::rad_to_deg(r.pose.theta) << " score " << r.score << " runner-up "
                  << r.runner_up_score << " evals " << r.evaluations);
    CHECK(std::abs(r.pose.x - at.x) <= kRes);
    CHECK(std::abs(r.pose.y - at.y) <= kRes);
    CHECK(angle_error(r.pose.theta, at.theta) <= hal::deg_to_rad(1.0));
    CHECK(r.margin > 0);
  }
}

TEST_CASE("a symmetric room shows as a small margin", "[integration]") {
  hal::Rng rng(34);
  RotatedGridSet set({360}, 128, 128);
  PooledGrid pooled({GlobalSearch::required_block(5)}, 128, 128);
  GlobalSearch search(GlobalSearchOptions{}, 360);
  auto margin_of = [&](const controller::testing::Scene& scene) {
    Place stored, rec;
    stored.scene = rec.scene = scene;
    sweep_place(stored, rng);
    sweep_place(rec, rng, {0.0, 0.0, hal::deg_to_rad(37.0)});
    REQUIRE(pooled.prepare(stored.grid));
    REQUIRE(set.prepare(rec.grid));
    const MatchResult r = run(search, set, pooled, Metric::kThreeState, 1 << 30);
    return std::pair{r.margin, r.runner_up};
  };
  const auto [symmetric, symmetric_runner_up] = margin_of(controller::testing::box_room(7.0, 4.0));
  const auto [asymmetric, unused] = margin_of(controller::testing::random_room(rng));
  INFO("symmetric margin " << symmetric << " asymmetric margin " << asymmetric);
  CHECK(symmetric * 5 < asymmetric);
  // The runner-up of the symmetric room is the half-turn.
  CHECK(angle_error(symmetric_runner_up.theta, hal::deg_to_rad(37.0 + 180.0)) <=
        hal::deg_to_rad(2.0));
}

TEST_CASE("global search gives the same result however it is sliced", "[unit]") {
  hal::Rng rng(35);
  Place stored, rec;
  sweep_place(stored, rng);
  rec.scene = stored.scene;
  sweep_place(rec, rng, {0.2, -0.1, 2.0});
  RotatedGridSet set({360}, 128, 128);
  PooledGrid pooled({GlobalSearch::required_block(5)}, 128, 128);
  REQUIRE(pooled.prepare(stored.grid));
  // The rotations are sliced too.
  REQUIRE(set.start(rec.grid));
  while (set.step(7) != SearchStatus::kDone) {
  }
  GlobalSearch search(GlobalSearchOptions{}, 360);
  for (const Metric m : {Metric::kThreeState, Metric::kKnownOnly}) {
    const MatchResult whole = run(search, set, pooled, m, 1 << 30);
    for (const std::int64_t budget : {1, 7}) {
      const MatchResult sliced = run(search, set, pooled, m, budget);
      CHECK(sliced.transform == whole.transform);
      CHECK(sliced.score == whole.score);
      CHECK(sliced.runner_up == whole.runner_up);
      CHECK(sliced.runner_up_score == whole.runner_up_score);
      CHECK(sliced.margin == whole.margin);
      CHECK(sliced.evaluations == whole.evaluations);
    }
  }
}

TEST_CASE("a heading prior window searches only its angles, exactly", "[integration]") {
  hal::Rng rng(37);
  EvidenceGridOptions small;
  small.width = small.height = 64;
  for (int trial = 0; trial < 4; ++trial) {
    const Place stored = taught_place(small, rng);
    const double truth = rng.uniform(-3.1, 3.1);
    const Place rec = revisit(stored, rng, {rng.uniform(-0.3, 0.3), rng.uniform(-0.3, 0.3), truth});
    RotatedGridSet full({72}, 64, 64), windowed({72}, 64, 64);
    REQUIRE(full.prepare(rec.grid));
    // The 5 deg steps within 30 deg of a centre near the truth (off the lattice: 12 of them),
    // across the +-180 deg seam in some trials.
    const controller::match::AngleWindow w =
        windowed.window_around(truth + 0.05, hal::deg_to_rad(30.0));
    REQUIRE(w.count == 12);
    REQUIRE(windowed.start(rec.grid, w));
    REQUIRE(windowed.step(1000) == SearchStatus::kDone);
    CHECK(windowed.built() == 12);
    GlobalSearchOptions o;
    o.window_cells = 3;
    o.refine = false;
    o.distinct_offset_cells = 2;
    PooledGrid pooled({GlobalSearch::required_block(3)}, 64, 64);
    REQUIRE(pooled.prepare(stored.grid));
    GlobalSearch search(o, 72);
    const MatchResult r = run(search, windowed, pooled, Metric::kThreeState, 1 << 30);
    REQUIRE(r.valid);
    const int bk = windowed.nearest_index(r.transform.theta);
    bool inside = false;
    int best = -1;
    for (int i = 0; i < w.count; ++i) {
      const int k = windowed.window_angle(i);
      inside = inside || k == bk;
      for (int x = -3; x <= 3; ++x)
        for (int y = -3; y <= 3; ++y) {
          // The windowed copies are the full set's copies at those angles.
          const int s = controller::match::fast_score(full, k, pooled, 0, x, y, Metric::kThreeState);
          REQUIRE(controller::match::fast_score(windowed, k, pooled, 0, x, y, Metric::kThreeState) == s);
          best = std::max(best, s);
        }
    }
    CHECK(inside);
    CHECK(r.score == best);
    CHECK(angle_error(r.transform.theta, truth) <= hal::deg_to_rad(5.0));
  }
}
