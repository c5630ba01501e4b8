#include <catch2/catch.hpp>

#include <algorithm>

#include "hal/nomad200_units.hpp"
#include "tests/support/sim_test_util.hpp"

using namespace magellan;
using namespace magellan::hal::sim;
using namespace magellan::hal::sim::test;
namespace nomad = magellan::hal::nomad200;

namespace {
constexpr int kRuns = 200;
const double kQx2 = nomad::kMetresPerIn10 * nomad::kMetresPerIn10 / 12.0;  // quantisation var
const double kQa2 = nomad::kRadPerDeg10 * nomad::kRadPerDeg10 / 12.0;

// True pose minus encoder pose at the end of a run that started at the origin, heading 0,
// where the encoder frame and the world frame coincide.
struct RunError {
  double x, y, theta, turret;
  double ideal;  // distance (m) or rotation (rad) the encoders counted
};

SimConfig with_odometry_only() {
  SimConfig c;
  c.odometry = default_sim_config().odometry;
  return c;
}

RunError straight_run(std::uint64_t seed, double distance) {
  Simulator sim(empty_world(), robot(), with_odometry_only(), seed);
  sim.set_sensors({false, false, false});
  const double v = 0.5;
  const double braking = v * v / (2 * robot().base.max_translation_accel);
  while (sim.read().encoder_x_m < distance - braking) run(sim, drive(v), 1);
  while (sim.truth().translation_mps != 0.0) run(sim, drive(0.0), 1);
  const auto& f = sim.read();
  const Truth& t = sim.truth();
  return {t.pose.x - f.encoder_x_m, t.pose.y - f.encoder_y_m,
          hal::wrap_angle(t.pose.theta - f.encoder_steering_rad),
          hal::wrap_angle(t.turret_rad - f.encoder_turret_rad), f.encoder_x_m};
}

RunError turn_run(std::uint64_t seed, int ticks) {
  Simulator sim(empty_world(), robot(), with_odometry_only(), seed);
  sim.set_sensors({false, false, false});
  double counted = 0.0, last = sim.read().encoder_steering_rad;
  auto tick = [&](double w) {
    run(sim, drive(0.0, w), 1);
    counted += hal::wrap_angle(sim.read().encoder_steering_rad - last);
    last = sim.read().encoder_steering_rad;
  };
  for (int k = 0; k < ticks; ++k) tick(0.8);
  while (sim.truth().steering_radps != 0.0) tick(0.0);
  const auto& f = sim.read();
  const Truth& t = sim.truth();
  return {t.pose.x, t.pose.y, hal::wrap_angle(t.pose.theta - f.encoder_steering_rad),
          hal::wrap_angle(t.turret_rad - f.encoder_turret_rad), counted};
}

std::vector<double> column(const std::vector<RunError>& runs, double RunError::*m) {
  std::vector<double> v;
  for (const auto& r : runs) v.push_back(r.*m);
  return v;
}

void check_law(const std::vector<double>& samples, double mean, double sd) {
  const Stats s = stats(samples);
  INFO("mean " << s.mean << " predicted " << mean << "; sd " << s.sd << " predicted " << sd);
  CHECK(std::abs(s.mean - mean) <= mean_tolerance(sd, s.n));
  CHECK(std::abs(s.sd - sd) <= sd_tolerance(sd, s.n));
}
}  // namespace

TEST_CASE("straight drives: odometry error matches the slip model", "[integration]") {
  const OdometryError o = default_sim_config().odometry;
  REQUIRE(o.translation_scale != 0.0);
  REQUIRE(o.rotation_drift != 0.0);
  std::vector<RunError> runs;
  for (int i = 0; i < kRuns; ++i) runs.push_back(straight_run(1000 + i, 10.0));
  const double D = runs[0].ideal;
  for (const auto& r : runs) REQUIRE(r.ideal == D);  // the encoders count the ideal motion
  REQUIRE(D == Approx(10.0).margin(0.05));
  // Along track: scale error plus a random walk of translation_sigma.
  check_law(column(runs, &RunError::x), o.translation_scale * D,
            std::sqrt(o.translation_sigma * o.translation_sigma * D + kQx2));
  // Heading: drift per metre plus a random walk of rotation_sigma_per_m.
  check_law(column(runs, &RunError::theta), o.rotation_drift * D,
            std::sqrt(o.rotation_sigma_per_m * o.rotation_sigma_per_m * D + kQa2));
  // Lateral: the integral of the heading error along the path, plus lateral slip.
  const double k = 1.0 + o.translation_scale;
  check_law(column(runs, &RunError::y), k * o.rotation_drift * D * D / 2,
            std::sqrt(k * k * o.rotation_sigma_per_m * o.rotation_sigma_per_m * D * D * D / 3 +
                      o.lateral_sigma * o.lateral_sigma * D + kQx2));
  // The turret rides on the base: its error is the body rotation error.
  for (const auto& r : runs) CHECK(std::abs(r.turret - r.theta) <= 2 * nomad::kRadPerDeg10);
}

TEST_CASE("turns in place: rotation error matches the slip model", "[integration]") {
  const OdometryError o = default_sim_config().odometry;
  REQUIRE(o.rotation_scale != 0.0);
  std::vector<RunError> runs;
  for (int i = 0; i < kRuns; ++i) runs.push_back(turn_run(5000 + i, 160));
  const double phi = runs[0].ideal;
  REQUIRE(phi > 2 * hal::kTwoPi - 0.5);  // about two full turns
  for (const auto& r : runs) {
    REQUIRE(r.ideal == Approx(phi).margin(1e-9));
    REQUIRE(r.x == 0.0);  // turning in place does not move the robot
    REQUIRE(r.y == 0.0);
  }
  check_law(column(runs, &RunError::theta), o.rotation_scale * phi,
            std::sqrt(o.rotation_sigma_per_rad * o.rotation_sigma_per_rad * phi + kQa2));
  for (const auto& r : runs) CHECK(std::abs(r.turret - r.theta) <= 2 * nomad::kRadPerDeg10);
}

TEST_CASE("the ideal robot's encoders follow the truth to quantisation", "[unit]") {
  Simulator sim(empty_world(), robot(), SimConfig{}, 1);
  sim.set_sensors({false, false, false});
  run(sim, drive(0.5, 0.3, -0.2), 100);
  const auto& f = sim.read();
  CHECK(std::abs(sim.truth().pose.x - f.encoder_x_m) <= 0.5 * nomad::kMetresPerIn10 + 1e-9);
  CHECK(std::abs(sim.truth().pose.y - f.encoder_y_m) <= 0.5 * nomad::kMetresPerIn10 + 1e-9);
  CHECK(std::abs(hal::wrap_angle(sim.truth().pose.theta - f.encoder_steering_rad)) <= 0.5 * nomad::kRadPerDeg10 + 1e-9);
  CHECK(std::abs(hal::wrap_angle(sim.truth().turret_rad - f.encoder_turret_rad)) <= 0.5 * nomad::kRadPerDeg10 + 1e-9);
  const Pose2 e = sim.encoder_pose();
  CHECK(e.x == f.encoder_x_m);
  CHECK(e.theta == Approx(hal::wrap_angle(f.encoder_steering_rad)));
}

namespace {
// A 100 m lab tour driven by the encoders alone: 20 legs of 2 to 8 m, each followed by a turn
// in place of 30 to 150 degrees either way. Returns the final position and heading error.
std::pair<double, double> tour(std::uint64_t seed) {
  Simulator sim(empty_world(), robot(), with_odometry_only(), seed);
  sim.set_sensors({false, false, false});
  hal::Rng legs(seed * 77);
  const double braking = 0.5 * 0.5 / (2 * robot().base.max_translation_accel);
  double heading = 0.0, driven = 0.0;
  while (driven < 99.0) {
    const double len = std::max(1.0, std::min(legs.uniform(2.0, 8.0), 100.0 - driven));
    const double x0 = sim.read().encoder_x_m, y0 = sim.read().encoder_y_m;
    while (std::hypot(sim.read().encoder_x_m - x0, sim.read().encoder_y_m - y0) < len - braking) run(sim, drive(0.5), 1);
    while (sim.truth().translation_mps != 0.0) run(sim, drive(0.0), 1);
    driven += std::hypot(sim.read().encoder_x_m - x0, sim.read().encoder_y_m - y0);
    heading += (legs.chance(0.5) ? 1 : -1) * legs.uniform(0.5, 2.6);
    for (int k = 0; k < 400; ++k) {
      const double e = hal::wrap_angle(heading - sim.read().encoder_steering_rad);
      if (std::abs(e) < 0.003 && sim.truth().steering_radps == 0.0) break;
      const double w = std::abs(e) < 0.003 ? 0.0 : std::clamp(2.0 * e, -0.8, 0.8);
      run(sim, drive(0.0, std::abs(w) < 0.02 && w != 0.0 ? std::copysign(0.02, w) : w), 1);
    }
  }
  const Truth& t = sim.truth();
  const auto& f = sim.read();
  return {std::hypot(t.pose.x - f.encoder_x_m, t.pose.y - f.encoder_y_m),
          std::abs(hal::wrap_angle(t.pose.theta - f.encoder_steering_rad))};
}
}  // namespace

TEST_CASE("the built-in slip calibration: 100 m of lab driving ends about a metre or two and a few degrees off", "[slow]") {
  std::vector<double> pos, head;
  for (int i = 0; i < 61; ++i) {
    const auto [p, h] = tour(100 + i);
    pos.push_back(p);
    head.push_back(h);
  }
  std::sort(pos.begin(), pos.end());
  std::sort(head.begin(), head.end());
  INFO("median position error " << pos[30] << " m, heading " << hal::rad_to_deg(head[30]) << " deg");
  CHECK(pos[30] > 0.5);
  CHECK(pos[30] < 3.0);
  CHECK(pos[54] < 4.0);  // 90th percentile
  CHECK(hal::rad_to_deg(head[30]) > 1.0);
  CHECK(hal::rad_to_deg(head[30]) < 6.0);
}
