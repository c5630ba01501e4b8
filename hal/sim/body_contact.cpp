#include "hal/sim/body_contact.hpp"

#include <algorithm>
#include <cmath>

namespace magellan::hal::sim {

namespace {
constexpr double kTouch = 1e-5;     // m: closer than this counts as touching (> kBackoff)
constexpr double kBackoff = 1e-6;   // m: a cut move stops this far short of the contact
constexpr double kArcEdge = hal::deg_to_rad(0.25);

Vec2 closest_point(Vec2 p, const Segment& s) {
  const Vec2 e = s.b - s.a;
  const double l2 = hal::dot(e, e);
  double t = l2 > 0 ? hal::dot(p - s.a, e) / l2 : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  return s.a + e * t;
}
}  // namespace

double free_fraction(const Scene& scene, Vec2 centre, Vec2 move, double radius, Vec2 push) {
  const double len = length(move);
  if (len <= 0.0) return 1.0;
  const Vec2 d = move * (1.0 / len);
  double best = len;
  bool blocked = false;

  if (scene.index) {
    const Vec2 end = centre + move;
    const double m = radius + 2.0 * kTouch;
    const Vec2 lo{std::min(centre.x, end.x) - m, std::min(centre.y, end.y) - m};
    const Vec2 hi{std::max(centre.x, end.x) + m, std::max(centre.y, end.y) + m};
    scene.index->for_each_in_box(lo, hi, [&](int i) {
      if (blocked) return;
      const Segment& s = scene.index->segment(i);
      const Vec2 gap = centre - closest_point(centre, s);
      if (length(gap) < radius + kTouch) {
        // Pushing into it stalls; moving away or along is free.
        if (hal::dot(d, gap) < 0.0 || hal::dot(push, gap) < 0.0) blocked = true;
        return;
      }
      // The swept circle meets the segment when the centre reaches the segment offset by
      // the radius towards the centre, or a circle of the radius round an endpoint.
      const Vec2 e = s.b - s.a;
      const double el = length(e);
      if (el > 0.0) {
        Vec2 n{-e.y / el, e.x / el};
        if (hal::dot(n, centre - s.a) < 0.0) n = -n;
        const Segment off{s.a + n * radius, s.b + n * radius};
        if (auto h = hal::intersect_ray_segment(centre, d, off, best, 0.0)) best = h->distance;
      }
      if (auto h = hal::intersect_ray_circle(centre, d, s.a, radius, best, 0.0)) best = h->distance;
      if (auto h = hal::intersect_ray_circle(centre, d, s.b, radius, best, 0.0)) best = h->distance;
    });
  }
  for (const PersonState& p : scene.people) {
    if (blocked) break;
    const double r = radius + p.radius_m;
    const Vec2 gap = centre - p.position;
    if (length(gap) < r + kTouch) {
      if (hal::dot(d, gap) < 0.0 || hal::dot(push, gap) < 0.0) blocked = true;
      continue;
    }
    if (auto h = hal::intersect_ray_circle(centre, d, p.position, r, best, 0.0)) best = h->distance;
  }
  if (blocked) return 0.0;
  if (best >= len) return 1.0;
  return std::max(0.0, best - kBackoff) / len;
}

std::uint32_t bumper_bits(const Scene& scene, Vec2 centre, double radius, double heading,
                          int segments, double tolerance) {
  if (segments <= 0) return 0;
  const double arc = hal::kTwoPi / segments;
  std::uint32_t bits = 0;
  auto press = [&](Vec2 towards) {
    const double rel = hal::wrap_angle_positive(std::atan2(towards.y, towards.x) - heading + 0.5 * arc);
    const int k = std::min(segments - 1, static_cast<int>(rel / arc));
    bits |= 1u << k;
    if (rel - k * arc < kArcEdge) bits |= 1u << ((k + segments - 1) % segments);
    if ((k + 1) * arc - rel < kArcEdge) bits |= 1u << ((k + 1) % segments);
  };
  const double reach = radius + tolerance;
  if (scene.index) {
    const Vec2 lo{centre.x - reach, centre.y - reach}, hi{centre.x + reach, centre.y + reach};
    scene.index->for_each_in_box(lo, hi, [&](int i) {
      const Vec2 q = closest_point(centre, scene.index->segment(i));
      if (length(q - centre) <= reach) press(q - centre);
    });
  }
  for (const PersonState& p : scene.people)
    if (length(p.position - centre) - p.radius_m <= reach) press(p.position - centre);
  return bits;
}

}  // namespace magellan::hal::sim
