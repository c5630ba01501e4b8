#include <catch2/catch.hpp>

#include <algorithm>
#include <memory>

#include "controller/match/fast_score.hpp"
#include "controller/match/reference_score.hpp"
#include "hal/rng.hpp"

using namespace magellan;
using controller::grid::EvidenceGrid;
using controller::grid::EvidenceGridOptions;
using controller::match::fast_score;
using controller::match::Metric;
using controller::match::PooledGrid;
using controller::match::reference_score;
using controller::match::RotatedGridSet;

namespace {

// A grid with structure: a sensed free blob, walls and boxes of occupied cells, salt of every
// state, unknown elsewhere (so that all three states and their borders occur).
void structured_grid(EvidenceGrid& g, hal::Rng& rng) {
  g.clear();
  const int w = g.width(), h = g.height();
  const double cx = rng.uniform(0.3, 0.7) * w, cy = rng.uniform(0.3, 0.7) * h;
  const double r = rng.uniform(0.2, 0.5) * std::min(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      if (std::hypot(x - cx, y - cy) < r) g.set_log_odds(x, y, -1 - int(rng.below(150)));
  const int walls = 2 + int(rng.below(6));
  for (int i = 0; i < walls; ++i) {
    double x = rng.uniform(0, w), y = rng.uniform(0, h);
    const double a = rng.uniform(0, hal::kTwoPi);
    const int len = 5 + int(rng.below(60));
    for (int s = 0; s < len; ++s, x += std::cos(a), y += std::sin(a))
      if (g.contains(int(x), int(y))) g.set_log_odds(int(x), int(y), 1 + int(rng.below(300)));
  }
  const int salt = int(rng.below(w * h / 10));
  for (int i = 0; i < salt; ++i)
    g.set_log_odds(int(rng.below(w)), int(rng.below(h)), int(rng.below(3)) * 50 - 50);
}

struct Case {
  EvidenceGridOptions rec, stored;
  int angles;
};

}  // namespace

TEST_CASE("fast scores equal the reference at the same transforms", "[unit]") {
  hal::Rng rng(20240611);
  const Case sizes[] = {
      {{}, {}, 360},
      {{}, {}, 720},
      {{.width = 64, .height = 48}, {.width = 64, .height = 48}, 90},
      {{.width = 64, .height = 64}, {.width = 96, .height = 80}, 180},
      {{.width = 96, .height = 80}, {.width = 40, .height = 60}, 100},
  };
  int compared = 0, nonzero_known = 0;
  for (int pair = 0; pair < 60; ++pair) {
    const Case& c = pair < 40 ? sizes[pair % 2] : sizes[2 + pair % 3];
    EvidenceGrid rec(c.rec), stored(c.stored);
    structured_grid(rec, rng);
    structured_grid(stored, rng);
    auto set = std::make_unique<RotatedGridSet>(controller::match::RotatedGridSetOptions{c.angles},
                                                rec.width(), rec.height());
    REQUIRE(set->prepare(rec));
    PooledGrid pooled({.max_block_cells = 1}, stored.width(), stored.height());
    REQUIRE(pooled.prepare(stored));
    REQUIRE(controller::match::compatible(*set, pooled));
    for (int i = 0; i < 100; ++i) {
      const int k = int(rng.below(c.angles));
      const int spread = i % 10 == 0 ? 160 : 24;  // some far offsets: partial or no overlap
      const int tx = int(rng.below(2 * spread + 1)) - spread;
      const int ty = int(rng.below(2 * spread + 1)) - spread;
      for (const Metric m : {Metric::kThreeState, Metric::kKnownOnly}) {
        const int fast = fast_score(*set, k, pooled, 0, tx, ty, m);
        const int ref = reference_score(rec, stored, {double(tx), double(ty), set->angle(k)}, m);
        INFO("pair " << pair << " angle " << k << " offset " << tx << "," << ty);
        REQUIRE(fast == ref);
        ++compared;
        nonzero_known += m == Metric::kKnownOnly && ref > 0;
      }
    }
  }
  CHECK(compared >= 10000);
  CHECK(nonzero_known > 4000);  // the cases overlap real structure, not just empty space
}

TEST_CASE("pooled levels bound every score in their block", "[unit]") {
  hal::Rng rng(99);
  int tight = 0, checked = 0;
  for (int pair = 0; pair < 8; ++pair) {
    EvidenceGrid rec, stored;
    structured_grid(rec, rng);
    structured_grid(stored, rng);
    auto set = std::make_unique<RotatedGridSet>(controller::match::RotatedGridSetOptions{36},
                                                rec.width(), rec.height());
    REQUIRE(set->prepare(rec));
    // Power-of-two blocks (16, 8, 4, 2) and a window-sized chain (11, 6, 3, 2).
    PooledGrid pooled({.max_block_cells = pair % 2 ? 11 : 16}, stored.width(), stored.height());
    REQUIRE(pooled.prepare(stored));
    REQUIRE(pooled.levels() == 4);
    for (int i = 0; i < 40; ++i) {
      const int k = int(rng.below(36)), level = 1 + int(rng.below(4));
      const int b = pooled.block(level);
      const int x0 = int(rng.below(41)) - 20, y0 = int(rng.below(41)) - 20;
      for (const Metric m : {Metric::kThreeState, Metric::kKnownOnly}) {
        const int bound = fast_score(*set, k, pooled, level, x0, y0, m);
        int best = -1;
        for (int dy = 0; dy < b; ++dy)
          for (int dx = 0; dx < b; ++dx)
            best = std::max(best, fast_score(*set, k, pooled, 0, x0 + dx, y0 + dy, m));
        REQUIRE(bound >= best);
        tight += bound - best < best / 5;
        ++checked;
      }
    }
  }
  CHECK(tight > checked / 4);  // the bounds are useful, not just valid
}

TEST_CASE("angle set covers 360 degrees", "[unit]") {
  const RotatedGridSet set({360}, 128, 128);
  CHECK(set.angle(0) == 0.0);
  CHECK(set.angle(90) == Approx(hal::kPi / 2));
  CHECK(set.angle(180) == Approx(-hal::kPi));
  CHECK(set.angle(270) == Approx(-hal::kPi / 2));
  for (int k = 0; k < 360; ++k) REQUIRE(set.nearest_index(set.angle(k)) == k);
  CHECK(set.nearest_index(hal::deg_to_rad(10.4)) == 10);
  CHECK(set.nearest_index(hal::deg_to_rad(-0.6)) == 359);
  CHECK(set.span() >= 184);
  CHECK_THROWS_AS(RotatedGridSet({360}, 127, 128), std::invalid_argument);
}

TEST_CASE("an angle window holds the angles within its half width, wrapping at 360", "[unit]") {
  RotatedGridSet set({360}, 128, 128);
  auto w = set.window_around(0.0, hal::deg_to_rad(6.0));
  CHECK(w.first == 354);
  CHECK(w.count == 13);
  const controller::grid::EvidenceGrid empty;
  REQUIRE(set.start(empty, w));
  CHECK(set.window_angle(0) == 354);
  CHECK(set.window_angle(6) == 0);
  CHECK(set.window_angle(12) == 6);
  w = set.window_around(hal::deg_to_rad(90.4), hal::deg_to_rad(2.0));
  CHECK(w.first == 89);
  CHECK(w.count == 4);  // 89, 90, 91, 92
  w = set.window_around(hal::deg_to_rad(10.5), 0.0);  // no lattice angle inside: the nearest
  CHECK(w.count == 1);
  CHECK((w.first == 10 || w.first == 11));
  CHECK(set.window_around(0.0, hal::kPi).count == 360);
  CHECK_FALSE(set.start(empty, {0, 0}));
  CHECK_FALSE(set.start(empty, {360, 1}));
  CHECK(set.start(empty, {358, 5}));
  CHECK(set.step(100) == controller::match::SearchStatus::kDone);
  CHECK(set.built() == 5);
}
