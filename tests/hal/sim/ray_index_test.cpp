#include <catch2/catch.hpp>

#include <limits>
#include <set>

#include "hal/rng.hpp"
#include "hal/sim/ray_index.hpp"
#include "tests/support/test_worlds.hpp"

using namespace magellan;
using namespace magellan::hal::sim;

namespace {
// The reference: every segment tested.
double brute_cast(const std::vector<Segment>& segs, Vec2 o, Vec2 d, double max_t, Vec2* normal) {
  double best = max_t;
  bool found = false;
  for (const auto& s : segs)
    if (auto h = hal::intersect_ray_segment(o, d, s, best)) {
      best = h->distance;
      *normal = h->normal;
      found = true;
    }
  return found ? best : std::numeric_limits<double>::infinity();
}

std::vector<Segment> random_segments(hal::Rng& rng, int n) {
  std::vector<Segment> segs;
  for (int i = 0; i < n; ++i) {
    const Vec2 a{rng.uniform(-10, 10), rng.uniform(-8, 8)};
    // Mostly short clutter, some long walls, some exactly on grid lines.
    const double len = i % 10 == 0 ? rng.uniform(5, 20) : rng.uniform(0.05, 1.5);
    Vec2 b = a + hal::unit(rng.uniform(0, hal::kTwoPi)) * len;
    if (i % 17 == 0) b = {a.x, a.y + len};
    segs.push_back({a, b});
  }
  segs.push_back({{0.0, -5}, {0.0, 5}});   // on a bucket boundary
  segs.push_back({{-5, 1.0}, {5, 1.0}});
  return segs;
}
}  // namespace

TEST_CASE("the ray index finds exactly the nearest hit a full scan finds", "[unit]") {
  hal::Rng rng(7);
  const auto segs = random_segments(rng, 400);
  for (double cell : {0.25, 0.5, 1.3}) {
    RayIndex::Options opt;
    opt.cell_m = cell;
    const RayIndex index(segs, opt);
    int hits = 0;
    for (int k = 0; k < 4000; ++k) {
      // Origins inside and outside the grid, rays along the axes too.
      const Vec2 o{rng.uniform(-14, 14), rng.uniform(-12, 12)};
      double a = rng.uniform(0, hal::kTwoPi);
      if (k % 50 == 0) a = (k / 50 % 4) * hal::kPi / 2;
      const Vec2 d = hal::unit(a);
      const double max_t = rng.uniform(0.1, 12.0);
      Vec2 n_ref;
      const double ref = brute_cast(segs, o, d, max_t, &n_ref);
      hal::RayHit h;
      const bool got = index.cast(o, d, max_t, &h);
      REQUIRE(got == std::isfinite(ref));
      if (got) {
        ++hits;
        REQUIRE(h.distance == Approx(ref).margin(1e-12));
        CHECK(hal::dot(h.normal, d) <= 0.0);
      }
    }
    CHECK(hits > 1000);  // the sample exercises hits as well as misses
  }
}

TEST_CASE("a ray visits only the buckets on its way", "[unit]") {
  const World w = test::fixture_world("three_rooms");
  std::vector<Segment> segs = w.walls;
  for (const auto& f : w.furniture)
    for (const auto& s : f.segments()) segs.push_back(s);
  REQUIRE(segs.size() > 200);
  const RayIndex index(segs);
  hal::RayHit h;
  // From the start pose towards the pillar in the lab.
  REQUIRE(index.cast({2.0, 5.5}, {1, 0}, 20.0, &h));
  CHECK(h.distance == Approx(1.75));  // the pillar at (4, 5.5), r = 0.25, at a vertex
  const auto before = index.counters();
  index.cast({1.0, 1.0}, hal::unit(0.3), 1.0, &h);
  const auto after = index.counters();
  // A 1 m ray crosses at most 1/0.5 + 2 buckets per axis: far fewer tests than segments.
  CHECK(after.cells - before.cells <= 6);
  CHECK(after.tests - before.tests < 20);
}

TEST_CASE("a box query yields every segment near the box once", "[unit]") {
  hal::Rng rng(11);
  const auto segs = random_segments(rng, 300);
  const RayIndex index(segs);
  for (int k = 0; k < 200; ++k) {
    const Vec2 c{rng.uniform(-10, 10), rng.uniform(-8, 8)};
    const double r = rng.uniform(0.1, 1.0);
    std::multiset<int> seen;
    index.for_each_in_box({c.x - r, c.y - r}, {c.x + r, c.y + r}, [&](int i) { seen.insert(i); });
    for (int i : seen) CHECK(seen.count(i) == 1);
    for (int i = 0; i < static_cast<int>(segs.size()); ++i)
      if (hal::distance_point_segment(c, segs[static_cast<std::size_t>(i)]) <= r)
        CHECK(seen.count(i) == 1);
  }
}

TEST_CASE("an index of nothing hits nothing", "[unit]") {
  const RayIndex index(std::vector<Segment>{});
  hal::RayHit h;
  CHECK_FALSE(index.cast({0, 0}, {1, 0}, 100.0, &h));
  int n = 0;
  index.for_each_in_box({-1, -1}, {1, 1}, [&](int) { ++n; });
  CHECK(n == 0);
}
