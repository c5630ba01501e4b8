// Planar geometry shared by every layer: vectors, rigid poses, angle wrapping and
// ray/segment intersection. SI units, REP-103 axes (x forward, y left, yaw CCW).
#pragma once

#include <cmath>
#include <numbers>
#include <optional>

namespace magellan::hal {

inline constexpr double kPi = std::numbers::pi;
inline constexpr double kTwoPi = 2.0 * std::numbers::pi;

constexpr double deg_to_rad(double deg) { return deg * (kPi / 180.0); }
constexpr double rad_to_deg(double rad) { return rad * (180.0 / kPi); }

// Wraps an angle into [-pi, pi).
inline double wrap_angle(double a) {
  a = std::fmod(a + kPi, kTwoPi);
  if (a < 0) a += kTwoPi;
  return a - kPi;
}

// Wraps an angle into [0, 2 pi).
inline double wrap_angle_positive(double a) {
  a = std::fmod(a, kTwoPi);
  if (a < 0) a += kTwoPi;
  return a;
}

struct Vec2 {
  double x = 0.0;  // m
  double y = 0.0;  // m

  constexpr Vec2 operator+(Vec2 o) const { return {x + o.x, y + o.y}; }
  constexpr Vec2 operator-(Vec2 o) const { return {x - o.x, y - o.y}; }
  constexpr Vec2 operator*(double s) const { return {x * s, y * s}; }
  constexpr Vec2 operator-() const { return {-x, -y}; }
  constexpr bool operator==(const Vec2&) const = default;
  double norm() const { return std::hypot(x, y); }
};

constexpr double dot(Vec2 a, Vec2 b) { return a.x * b.x + a.y * b.y; }
constexpr double cross(Vec2 a, Vec2 b) { return a.x * b.y - a.y * b.x; }
inline Vec2 unit(double angle) { return {std::cos(angle), std::sin(angle)}; }

// A rigid transform in the plane: the pose of a child frame in a parent frame.
struct Pose2 {
  double x = 0.0;      // m
  double y = 0.0;      // m
  double theta = 0.0;  // rad

  constexpr bool operator==(const Pose2&) const = default;
  Vec2 translation() const { return {x, y}; }

  // Maps a point from the child frame into the parent frame.
  Vec2 apply(Vec2 p) const {
    const double c = std::cos(theta), s = std::sin(theta);
    return {x + c * p.x - s * p.y, y + s * p.x + c * p.y};
  }
  // this * o: first o, then this (o is expressed in this pose's child frame).
  Pose2 operator*(const Pose2& o) const {
    const Vec2 t = apply({o.x, o.y});
    return {t.x, t.y, wrap_angle(theta + o.theta)};
  }
  Pose2 inverse() const {
    const double c = std::cos(theta), s = std::sin(theta);
    return {-(c * x + s * y), -(-s * x + c * y), wrap_angle(-theta)};
  }
};

struct Segment {
  Vec2 a;
  Vec2 b;
  double length() const { return (b - a).norm(); }
};

struct RayHit {
  double distance = 0.0;  // m along the (unit) ray direction
  Vec2 normal;            // unit normal of the surface, facing the ray origin
};

// Intersection of the ray origin + t*dir (dir of unit length, t in (min_t, max_t]) with
// a segment. Returns the distance and the surface normal facing the ray, or nothing.
inline std::optional<RayHit> intersect_ray_segment(Vec2 origin, Vec2 dir, const Segment& s,
                                                   double max_t, double min_t = 1e-9) {
  const Vec2 e = s.b - s.a;
  const double denom = cross(dir, e);
  if (std::abs(denom) < 1e-15) return std::nullopt;  // parallel
  const Vec2 w = s.a - origin;
  const double t = cross(w, e) / denom;
  const double u = cross(w, dir) / denom;
  if (t <= min_t || t > max_t || u < 0.0 || u > 1.0) return std::nullopt;
  const double len = e.norm();
  Vec2 n{-e.y / len, e.x / len};
  if (dot(n, dir) > 0) n = -n;
  return RayHit{t, n};
}

// Intersection of a ray with a circle (first crossing from outside).
inline std::optional<RayHit> intersect_ray_circle(Vec2 origin, Vec2 dir, Vec2 centre,
                                                  double radius, double max_t,
                                                  double min_t = 1e-9) {
  const Vec2 oc = origin - centre;
  const double b = dot(oc, dir);
  const double c = dot(oc, oc) - radius * radius;
  const double disc = b * b - c;
  if (disc < 0.0) return std::nullopt;
  const double t = -b - std::sqrt(disc);
  if (t <= min_t || t > max_t) return std::nullopt;
  const Vec2 p = origin + dir * t;
  const Vec2 d = p - centre;
  const double len = d.norm();
  return RayHit{t, len > 0 ? d * (1.0 / len) : -dir};
}

// Distance from a point to a segment.
inline double distance_point_segment(Vec2 p, const Segment& s) {
  const Vec2 e = s.b - s.a;
  const double l2 = dot(e, e);
  double t = l2 > 0 ? dot(p - s.a, e) / l2 : 0.0;
  t = t < 0 ? 0 : (t > 1 ? 1 : t);
  return (p - (s.a + e * t)).norm();
}

}  // namespace magellan::hal
