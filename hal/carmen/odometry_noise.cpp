#include "hal/carmen/odometry_noise.hpp"

#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

namespace magellan::hal::carmen {

namespace {
OdometryNoise nomad() {
  OdometryNoise n;
  n.translation_scale = 0.03;
  n.translation_sigma = 0.02;
  n.lateral_sigma = 0.01;
  n.rotation_drift = 0.0005;
  n.rotation_scale = 0.0015;
  n.rotation_sigma_per_m = 0.0025;
  n.rotation_sigma_per_rad = 0.005;
  return n;
}
}  // namespace

void check(const OdometryNoise& n) {
  const std::pair<const char*, double> terms[] = {
      {"translation_scale", n.translation_scale}, {"translation_sigma", n.translation_sigma},
      {"lateral_sigma", n.lateral_sigma},         {"rotation_drift", n.rotation_drift},
      {"rotation_scale", n.rotation_scale},       {"rotation_sigma_per_m", n.rotation_sigma_per_m},
      {"rotation_sigma_per_rad", n.rotation_sigma_per_rad}};
  for (const auto& [name, v] : terms) {
    const bool scale = std::string(name).find("scale") != std::string::npos;
    if (!(v >= 0.0 && v < (scale ? 0.5 : 1.0)))
      throw std::invalid_argument(std::string("odometry noise ") + name + " = " + std::to_string(v) +
                                  " is out of range [0, " + (scale ? "0.5)" : "1)"));
  }
}

std::optional<OdometryNoise> odometry_noise_profile(std::string_view name) {
  if (name == "none") return OdometryNoise{};
  if (name == "nomad") return nomad();
  if (name == "rough") {
    OdometryNoise n = nomad();
    for (double* v : {&n.translation_scale, &n.translation_sigma, &n.lateral_sigma, &n.rotation_drift,
                      &n.rotation_scale, &n.rotation_sigma_per_m, &n.rotation_sigma_per_rad})
      *v *= 2.0;
    return n;
  }
  return std::nullopt;
}

std::vector<std::string> odometry_noise_profiles() { return {"none", "nomad", "rough"}; }

Pose2 noisy_increment(const OdometryNoise& n, const Pose2& t, Rng& rng) {
  const double z_t = rng.normal(), z_l = rng.normal(), z_r = rng.normal();
  const double d = std::hypot(t.x, t.y), turned = std::abs(t.theta);
  const double sd_t = n.translation_sigma * std::sqrt(d);
  const double sd_l = n.lateral_sigma * std::sqrt(d);
  const double sd_r = std::sqrt(n.rotation_sigma_per_m * n.rotation_sigma_per_m * d +
                                n.rotation_sigma_per_rad * n.rotation_sigma_per_rad * turned);
  return {t.x * (1.0 - n.translation_scale) + sd_t * z_t, t.y + sd_l * z_l,
          t.theta * (1.0 - n.rotation_scale) - n.rotation_drift * d + sd_r * z_r};
}

}  // namespace magellan::hal::carmen
