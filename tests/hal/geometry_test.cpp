#include <catch2/catch.hpp>

#include "hal/geometry.hpp"

using namespace magellan::hal;

TEST_CASE("a ray hits a segment at the right distance with the normal facing it", "[unit]") {
  const Segment wall{{2, -1}, {2, 1}};
  auto h = intersect_ray_segment({0, 0}, {1, 0}, wall, 10.0);
  REQUIRE(h);
  CHECK(h->distance == Approx(2.0));
  CHECK(h->normal.x == Approx(-1.0));  // towards the origin, whichever way the segment runs
  CHECK(h->normal.y == Approx(0.0).margin(1e-12));
  const Segment reversed{{2, 1}, {2, -1}};
  auto r = intersect_ray_segment({0, 0}, {1, 0}, reversed, 10.0);
  REQUIRE(r);
  CHECK(r->normal.x == Approx(-1.0));
  // From the other side the normal turns round.
  auto back = intersect_ray_segment({5, 0.5}, {-1, 0}, wall, 10.0);
  REQUIRE(back);
  CHECK(back->distance == Approx(3.0));
  CHECK(back->normal.x == Approx(1.0));
  // An oblique ray: distance along the ray, not perpendicular distance.
  const Vec2 d = unit(deg_to_rad(20));
  auto o = intersect_ray_segment({0, 0}, d, wall, 10.0);
  REQUIRE(o);
  CHECK(o->distance == Approx(2.0 / std::cos(deg_to_rad(20))));
  CHECK(dot(o->normal, d) < 0);
}

TEST_CASE("ray and segment: parallel, range, endpoints and behind the origin", "[unit]") {
  const Segment s{{0, 1}, {4, 1}};
  CHECK_FALSE(intersect_ray_segment({0, 0}, {1, 0}, s, 10.0));   // parallel
  CHECK_FALSE(intersect_ray_segment({0, 1}, {1, 0}, s, 10.0));   // collinear counts as parallel
  CHECK_FALSE(intersect_ray_segment({2, 0}, {0, 1}, s, 0.99));   // beyond max range
  CHECK(intersect_ray_segment({2, 0}, {0, 1}, s, 1.0));          // max range is inclusive
  CHECK_FALSE(intersect_ray_segment({2, 2}, {0, 1}, s, 10.0));   // segment behind the origin
  // Endpoints are part of the segment; just past them is not.
  auto a = intersect_ray_segment({0, 0}, {0, 1}, s, 10.0);
  REQUIRE(a);
  CHECK(a->distance == Approx(1.0));
  CHECK(intersect_ray_segment({4, 0}, {0, 1}, s, 10.0));
  CHECK_FALSE(intersect_ray_segment({4.001, 0}, {0, 1}, s, 10.0));
  CHECK_FALSE(intersect_ray_segment({-0.001, 0}, {0, 1}, s, 10.0));
  // A ray starting on the segment does not hit it (min_t excludes the origin).
  CHECK_FALSE(intersect_ray_segment({2, 1}, {0, 1}, s, 10.0));
}

TEST_CASE("a ray meets a circle at its first crossing", "[unit]") {
  auto h = intersect_ray_circle({0, 0}, {1, 0}, {3, 0}, 0.5, 10.0);
  REQUIRE(h);
  CHECK(h->distance == Approx(2.5));
  CHECK(h->normal.x == Approx(-1.0));
  CHECK_FALSE(intersect_ray_circle({0, 0}, {1, 0}, {3, 0.6}, 0.5, 10.0));  // passes beside
  CHECK_FALSE(intersect_ray_circle({0, 0}, {-1, 0}, {3, 0}, 0.5, 10.0));   // behind
  CHECK_FALSE(intersect_ray_circle({0, 0}, {1, 0}, {3, 0}, 0.5, 2.0));     // out of range
  // A grazing ray touches it tangentially with the normal perpendicular to the ray.
  auto g = intersect_ray_circle({0, 0.5}, {1, 0}, {3, 0}, 0.5, 10.0);
  REQUIRE(g);
  CHECK(g->distance == Approx(3.0));
  CHECK(g->normal.y == Approx(1.0));
}

TEST_CASE("point to segment distance and angle wrapping", "[unit]") {
  const Segment s{{0, 0}, {2, 0}};
  CHECK(distance_point_segment({1, 1}, s) == Approx(1.0));
  CHECK(distance_point_segment({3, 0}, s) == Approx(1.0));
  CHECK(distance_point_segment({-3, 4}, s) == Approx(5.0));
  CHECK(wrap_angle(kPi) == Approx(-kPi));
  CHECK(wrap_angle(3 * kPi / 2) == Approx(-kPi / 2));
  CHECK(wrap_angle(-kPi / 2) == Approx(-kPi / 2));
  CHECK(wrap_angle_positive(-kPi / 2) == Approx(3 * kPi / 2));
  const Pose2 p{1, 2, kPi / 2};
  const Vec2 q = p.apply({1, 0});
  CHECK(q.x == Approx(1.0));
  CHECK(q.y == Approx(3.0));
  const Pose2 i = p * p.inverse();
  CHECK(i.x == Approx(0.0).margin(1e-12));
  CHECK(i.y == Approx(0.0).margin(1e-12));
  CHECK(i.theta == Approx(0.0).margin(1e-12));
}
