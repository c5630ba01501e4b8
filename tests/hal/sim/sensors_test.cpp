#include <catch2/catch.hpp>

#include "hal/nomad200_units.hpp"
#include "hal/sim/ray_index.hpp"
#include "hal/sim/sonar_sim.hpp"
#include "tests/support/sim_test_util.hpp"

using namespace magellan;
using namespace magellan::hal::sim;
using namespace magellan::hal::sim::test;

namespace {
// Readings of one sensor over n periods of a robot standing still.
template <typename F>
std::vector<double> collect(Simulator& sim, int n, F reading) {
  std::vector<double> out;
  for (int i = 0; i < n; ++i) {
    sim.write(drive(0.0));
    sim.advance();
    out.push_back(reading(sim.read()));
  }
  return out;
}

double q(double m) { return hal::nomad200::in10_to_metres(hal::nomad200::metres_to_in10(m)); }
}  // namespace

TEST_CASE("sonar facing a wall reads the true range with the configured noise", "[unit]") {
  const auto r = robot();
  const SimConfig cfg = noisy_no_faults();
  Simulator sim(wall_world(2.0), r, cfg, 1);
  const double truth = 2.0 - r.sonar.mount_radius_m;  // sonar 0 looks straight at the wall
  const int n = 3000;
  const Stats s = stats(collect(sim, n, [](const hal::SensorFrame& f) { return f.sonar_range_m[0]; }));
  const double sigma = cfg.sonar.sigma_m + cfg.sonar.sigma_fraction * truth;
  CHECK(std::abs(s.mean - truth) <= mean_tolerance(sigma, n) + 1e-6);
  // Quantisation to 0.1 in adds its own (small) variance.
  const double expected_sd = std::sqrt(sigma * sigma + std::pow(hal::nomad200::kMetresPerIn10, 2) / 12);
  CHECK(std::abs(s.sd - expected_sd) <= sd_tolerance(expected_sd, n));
  // The sonar looking away sees nothing.
  CHECK(sim.read().sonar_range_m[8] == Approx(q(r.sonar.max_range_m)));
  CHECK(sim.read().sonar_fresh == 0xFFFF);
  CHECK(sim.stats().sonar_readings == 16u * (n + 1));
  CHECK(sim.stats().specular_readings == 0);
  CHECK(sim.sonar_specular() == 0);
}

TEST_CASE("sonar at a grazing angle beyond the specular threshold reads long or nothing", "[unit]") {
  const auto r = robot();
  SimConfig cfg;  // no noise, but specular reflection as configured for the robot
  cfg.sonar.specular_threshold_rad = default_sim_config().sonar.specular_threshold_rad;
  cfg.sonar.max_bounces = 2;
  REQUIRE(cfg.sonar.specular_threshold_rad == Approx(hal::deg_to_rad(37.0)));
  // A long wall along y = 1; sonar 0 looks 25 degrees off the wall's direction, so every
  // ray of its 25 degree cone meets the wall at more than 52 degrees of incidence.
  World w;
  w.walls.push_back({{-20, 1}, {20, 1}});
  Simulator sim(w, r, cfg, 1);
  sim.place_robot({0, 0, 0}, hal::deg_to_rad(25));
  const double along_axis = (1.0 - r.sonar.mount_radius_m * std::sin(hal::deg_to_rad(25))) / std::sin(hal::deg_to_rad(25));
  CHECK(sim.cast({r.sonar.mount_radius_m * std::cos(hal::deg_to_rad(25)), r.sonar.mount_radius_m * std::sin(hal::deg_to_rad(25))},
                 hal::deg_to_rad(25), 10.0) == Approx(along_axis));
  CHECK(sim.read().sonar_range_m[0] == Approx(q(r.sonar.max_range_m)));  // mirrored away
  const auto specular_before = sim.stats().specular_readings;
  CHECK(specular_before >= 1);

  // With a wall across the far end, the mirrored pulse comes back over the longer path.
  w.walls.push_back({{5, -20}, {5, 20}});
  Simulator sim2(w, r, cfg, 1);
  sim2.place_robot({0, 0, 0}, hal::deg_to_rad(25));
  const double reading = sim2.read().sonar_range_m[0];
  CHECK(reading > along_axis + 1.0);
  CHECK(reading < r.sonar.max_range_m - 0.5);
  CHECK(sim2.stats().specular_readings >= 1);
  CHECK((sim2.sonar_specular() & 1u) != 0);  // the reading of sonar 0 is marked as such
  // Head on, the same sonar reads the perpendicular distance.
  sim2.place_robot({0, 0, 0}, hal::deg_to_rad(90));
  CHECK(sim2.read().sonar_range_m[0] == Approx(q(1.0 - r.sonar.mount_radius_m)).margin(0.002));
  CHECK((sim2.sonar_specular() & 1u) == 0);
}

TEST_CASE("sonar ping: the cone's nearest return, reflections followed up to max bounces", "[unit]") {
  hal::SonarConfig g = robot().sonar;
  SonarModel m;
  m.rays = 7;
  m.specular_threshold_rad = hal::deg_to_rad(37.0);
  // A corridor: the pulse travels down it between two walls and returns from its end.
  std::vector<Segment> segs{{{-1, 0.5}, {30, 0.5}}, {{-1, -0.5}, {30, -0.5}}, {{3, -0.5}, {3, 0.5}}};
  const RayIndex index(segs);
  Scene scene;
  scene.index = &index;
  m.max_bounces = 0;
  const SonarEcho direct = SonarSim(g, m).ping(scene, {0, 0}, {1, 0});
  REQUIRE(direct.echo);
  CHECK(direct.range_m == Approx(3.0));  // the axis ray hits the end wall head on
  CHECK_FALSE(direct.specular);
  // Looking 30 degrees up the corridor: every ray meets the side walls at 47.5 to 72.5
  // degrees of incidence, so with no bounces followed every ray is lost.
  const Vec2 axis = hal::unit(hal::deg_to_rad(30));
  const SonarEcho lost = SonarSim(g, m).ping(scene, {0, 0}, axis);
  CHECK_FALSE(lost.echo);
  CHECK(lost.specular);
  // Followed, the 17.5 degree ray bounces once and meets the end wall at 17.5 degrees: the
  // shortest return, over the whole zigzag path.
  m.max_bounces = 2;
  const SonarEcho bounced = SonarSim(g, m).ping(scene, {0, 0}, axis);
  REQUIRE(bounced.echo);
  CHECK(bounced.specular);
  CHECK(bounced.range_m == Approx(3.0 / std::cos(hal::deg_to_rad(17.5))));
  // A longer corridor needs more bounces than allowed: lost again.
  std::vector<Segment> deep{{{-1, 0.5}, {30, 0.5}}, {{-1, -0.5}, {30, -0.5}}, {{12, -0.5}, {12, 0.5}}};
  const RayIndex deep_index(deep);
  Scene deep_scene;
  deep_scene.index = &deep_index;
  const SonarEcho too_deep = SonarSim(g, m).ping(deep_scene, {0, 0}, axis);
  CHECK_FALSE(too_deep.echo);
  CHECK(too_deep.specular);
}

TEST_CASE("sonar reads max range with nothing in range and the minimum when too close", "[unit]") {
  const auto r = robot();
  Simulator sim(empty_world(), r, noisy_no_faults(), 3);
  for (int i = 0; i < 16; ++i) CHECK(sim.read().sonar_range_m[static_cast<std::size_t>(i)] == Approx(q(r.sonar.max_range_m)));
  CHECK(sim.read().ir_range_m[0] == Approx(q(r.ir.max_range_m)));
  CHECK(sim.read().laser_range_m[10] == Approx(q(r.laser.max_range_m)));
  CHECK(sim.stats().specular_readings == 0);

  // A wall 5 cm in front of the transducer: below the minimum range.
  Simulator near(wall_world(r.sonar.mount_radius_m + 0.05), r, noisy_no_faults(), 3);
  const auto v = collect(near, 200, [](const hal::SensorFrame& f) { return f.sonar_range_m[0]; });
  for (double x : v) REQUIRE(x == Approx(q(r.sonar.min_range_m)));
}

TEST_CASE("sonar with dropouts and crosstalk", "[unit]") {
  const auto r = robot();
  SimConfig cfg;
  cfg.sonar.dropout_probability = 0.2;
  cfg.sonar.crosstalk_probability = 0.25;
  Simulator sim(wall_world(3.0), r, cfg, 5);
  const double truth = q(3.0 - r.sonar.mount_radius_m);
  int dropouts = 0, short_ones = 0, exact = 0;
  const int n = 4000;
  for (double x : collect(sim, n, [](const hal::SensorFrame& f) { return f.sonar_range_m[0]; })) {
    if (x == Approx(q(r.sonar.max_range_m))) ++dropouts;
    else if (x < truth - 0.003) ++short_ones;
    else if (x == Approx(truth)) ++exact;
  }
  CHECK(dropouts + short_ones + exact >= n - 5);  // crosstalk can land within a tenth of an inch
  // Binomial counts: dropout p = 0.2; crosstalk 0.8 * 0.25 = 0.2 of all readings.
  CHECK(std::abs(dropouts - 0.2 * n) <= 4 * std::sqrt(n * 0.2 * 0.8));
  CHECK(std::abs(short_ones - 0.2 * n) <= 4 * std::sqrt(n * 0.2 * 0.8) + 5);
}

TEST_CASE("IR reads the range inside its limit and max range beyond it", "[unit]") {
  const auto r = robot();
  const SimConfig cfg = noisy_no_faults();
  const double inside = 0.40;
  Simulator sim(wall_world(r.ir.mount_radius_m + inside), r, cfg, 9);
  const int n = 2000;
  const Stats s = stats(collect(sim, n, [](const hal::SensorFrame& f) { return f.ir_range_m[0]; }));
  CHECK(std::abs(s.mean - inside) <= mean_tolerance(cfg.ir.sigma_m, n) + 1e-6);
  CHECK(std::abs(s.sd - cfg.ir.sigma_m) <= sd_tolerance(cfg.ir.sigma_m, n) + 0.001);
  CHECK(sim.read().ir_fresh == 0xFFFF);
  CHECK(sim.stats().ir_readings == 16u * (n + 1));

  Simulator far(wall_world(r.ir.mount_radius_m + r.ir.max_range_m + 0.1), r, cfg, 9);
  for (double x : collect(far, 200, [](const hal::SensorFrame& f) { return f.ir_range_m[0]; }))
    REQUIRE(x == Approx(q(r.ir.max_range_m)));
  // The sonar still sees that wall.
  CHECK(far.read().sonar_range_m[0] < 1.0);
}

TEST_CASE("laser rays read a wall along their bearings and lose oblique returns", "[unit]") {
  const auto r = robot();
  const SimConfig cfg = noisy_no_faults();
  Simulator sim(wall_world(3.0), r, cfg, 13);
  const int n = 400;
  std::vector<std::vector<double>> rays(static_cast<std::size_t>(r.laser.rays));
  for (int i = 0; i < n; ++i) {
    sim.write(drive(0.0));
    sim.advance();
    REQUIRE(sim.read().laser_count == r.laser.rays);
    for (int k = 0; k < r.laser.rays; ++k) rays[static_cast<std::size_t>(k)].push_back(sim.read().laser_range_m[static_cast<std::size_t>(k)]);
  }
  for (int k = 0; k < r.laser.rays; ++k) {
    const double truth = (3.0 - r.laser.mount_offset_m) / std::cos(r.laser_angle(k));
    const Stats s = stats(rays[static_cast<std::size_t>(k)]);
    CHECK(std::abs(s.mean - truth) <= mean_tolerance(cfg.laser.sigma_m, n) + 1e-6);
    CHECK(std::abs(s.sd - cfg.laser.sigma_m) <= sd_tolerance(cfg.laser.sigma_m, n) + 0.001);
  }
  CHECK(sim.stats().laser_readings == static_cast<std::uint64_t>(r.laser.rays) * (n + 1));
  // Turret at 10 degrees off the wall line: incidence 75 to 85 degrees, all beyond 75 - lost.
  World w;
  w.walls.push_back({{-20, 1}, {40, 1}});
  Simulator oblique(w, r, cfg, 13);
  oblique.place_robot({0, 0, 0}, hal::deg_to_rad(10.0));
  for (int k = 0; k < r.laser.rays - 1; ++k)
    CHECK(oblique.read().laser_range_m[static_cast<std::size_t>(k)] == Approx(q(r.laser.max_range_m)));
  // Head on they come back.
  oblique.place_robot({0, 0, 0}, hal::deg_to_rad(90.0));
  CHECK(oblique.read().laser_range_m[10] == Approx(1.0 - r.laser.mount_offset_m).margin(0.06));
}

TEST_CASE("the laser scan carries the encoder turret angle", "[unit]") {
  Simulator sim(box_world(6, 6), robot(), SimConfig{}, 1);
  run(sim, drive(0.0, 0.0, 0.5), 7);
  const auto& f = sim.read();
  CHECK(f.laser_turret_rad == f.encoder_turret_rad);
  CHECK(f.encoder_turret_rad > 0.2);
}

TEST_CASE("every sensor sees people, and not once they are switched off", "[unit]") {
  const auto r = robot();
  World w;
  Person p;
  p.name = "standing";
  p.path = {{0.8, 0.0}};
  p.radius_m = 0.25;
  w.people.push_back(p);
  Simulator sim(w, r, SimConfig{}, 1);
  const double sonar = 0.8 - 0.25 - r.sonar.mount_radius_m;
  CHECK(sim.read().sonar_range_m[0] == Approx(q(sonar)));
  CHECK(sim.read().ir_range_m[0] == Approx(q(sonar)));  // within IR range
  CHECK(sim.read().laser_range_m[10] == Approx(q(0.8 - 0.25 - r.laser.mount_offset_m)));
  CHECK(sim.cast({0, 0}, 0.0, 5.0) == Approx(0.55));
  REQUIRE(sim.people().size() == 1);
  sim.set_people_enabled(false);
  CHECK(sim.people().empty());
  sim.advance();
  CHECK(sim.read().sonar_range_m[0] == Approx(q(r.sonar.max_range_m)));
  CHECK(sim.read().ir_range_m[0] == Approx(q(r.ir.max_range_m)));
  CHECK(sim.cast({0, 0}, 0.0, 5.0) == Approx(5.0));
}

TEST_CASE("switched-off sensors are not computed and not marked fresh", "[unit]") {
  Simulator sim(box_world(5, 5), robot(), SimConfig{}, 1);
  sim.set_sensors({false, true, false});
  sim.advance();
  CHECK(sim.read().sonar_fresh == 0);
  CHECK(sim.read().ir_fresh == 0xFFFF);
  CHECK(sim.read().laser_count == 0);
  CHECK(sim.stats().sonar_readings == 16);  // only the first frame's
}
