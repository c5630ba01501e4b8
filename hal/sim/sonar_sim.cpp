#include "hal/sim/sonar_sim.hpp"

#include <algorithm>
#include <cmath>

namespace magellan::hal::sim {

namespace {
constexpr double kBounceMinT = 1e-6;  // m: a reflected ray does not meet its own surface again
}

SonarSim::SonarSim(const hal::SonarConfig& geometry, const SonarModel& model)
    : geometry_(geometry), model_(model), cos_specular_(std::cos(model.specular_threshold_rad)) {
  for (int i = 0; i < geometry_.count; ++i)
    bearings_.push_back(hal::unit(geometry_.first_angle_rad + i * geometry_.spacing_rad));
  const int rays = std::max(1, model_.rays);
  for (int k = 0; k < rays; ++k) {
    const double a = rays == 1 ? 0.0 : -0.5 * geometry_.cone_rad + k * geometry_.cone_rad / (rays - 1);
    fan_.push_back(hal::unit(a));
  }
}

SonarSim::Trace SonarSim::trace(const Scene& scene, Vec2 o, Vec2 d) const {
  Trace t;
  double travelled = 0.0, min_t = 1e-9;
  hal::RayHit hit;
  for (;;) {
    const double left = geometry_.max_range_m - travelled;
    if (left <= 0.0 || !scene.cast(o, d, left, &hit, min_t)) return t;
    travelled += hit.distance;
    if (-hal::dot(d, hit.normal) >= cos_specular_) {
      t.echo = true;
      t.range_m = travelled;
      return t;
    }
    if (t.bounces >= model_.max_bounces) {
      ++t.bounces;  // lost to the reflection that was not followed
      return t;
    }
    ++t.bounces;
    o = o + d * hit.distance;
    d = d - hit.normal * (2.0 * hal::dot(d, hit.normal));
    min_t = kBounceMinT;
  }
}

SonarEcho SonarSim::ping(const Scene& scene, Vec2 origin, Vec2 axis) const {
  SonarEcho e;
  bool all_lost_to_reflection = true;
  for (const Vec2& f : fan_) {
    const Trace t = trace(scene, origin, rotate(f, axis));
    if (t.echo) {
      if (!e.echo || t.range_m < e.range_m) {
        e.echo = true;
        e.range_m = t.range_m;
        e.specular = t.bounces > 0;
      }
    } else if (t.bounces == 0) {
      all_lost_to_reflection = false;
    }
  }
  if (!e.echo) e.specular = all_lost_to_reflection;
  return e;
}

SonarReading SonarSim::read(const Scene& scene, Vec2 centre, Vec2 turret_dir, int i,
                            hal::Rng& rng) const {
  const Vec2 axis = rotate(bearings_[static_cast<std::size_t>(i)], turret_dir);
  const SonarEcho e = ping(scene, centre + axis * geometry_.mount_radius_m, axis);
  const double lo = geometry_.min_range_m, hi = geometry_.max_range_m;
  SonarReading r;
  if (rng.chance(model_.dropout_probability)) {
    r.range_m = hi;
  } else if (rng.chance(model_.crosstalk_probability)) {
    r.range_m = rng.uniform(lo, e.echo ? std::max(lo, e.range_m) : hi);
  } else if (e.echo) {
    const double sigma = model_.sigma_m + model_.sigma_fraction * e.range_m;
    r.range_m = std::clamp(e.range_m + sigma * rng.normal(), lo, hi);
    r.specular = e.specular;
  } else {
    r.range_m = hi;
    r.specular = e.specular;
  }
  return r;
}

}  // namespace magellan::hal::sim
