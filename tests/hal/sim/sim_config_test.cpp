#include <catch2/catch.hpp>

#include "hal/io/config_error.hpp"
#include "hal/sim/sim_config.hpp"

using namespace magellan;
using namespace magellan::hal::sim;

TEST_CASE("the built-in [sim] table loads with realistic values", "[unit]") {
  const SimConfig c = default_sim_config();
  CHECK(c.physics_substeps == 4);
  CHECK(c.sonar.rays == 7);
  CHECK(c.sonar.max_bounces == 2);
  CHECK(hal::rad_to_deg(c.sonar.specular_threshold_rad) == Approx(37.0));
  CHECK(c.sonar.sigma_m == Approx(0.01));
  CHECK(c.sonar.sigma_fraction == Approx(0.01));
  CHECK(c.sonar.dropout_probability > 0.0);
  CHECK(c.sonar.dropout_probability < 0.05);
  CHECK(c.ir.sigma_m == Approx(0.015));
  CHECK(c.laser.sigma_m == Approx(0.01));
  CHECK(hal::rad_to_deg(c.laser.max_incidence_rad) == Approx(75.0));
  CHECK(c.odometry.translation_scale == Approx(0.03));
  CHECK(c.odometry.rotation_drift > 0.0);
}

TEST_CASE("sim config: left-out keys keep the ideal values", "[unit]") {
  const SimConfig c = parse_sim_config("[sim]\n[sim.sonar]\nsigma_m = 0.02\n", "t.toml");
  CHECK(c.sonar.sigma_m == Approx(0.02));
  CHECK(c.sonar.sigma_fraction == 0.0);
  CHECK(c.sonar.specular_threshold_rad == Approx(hal::kPi / 2));
  CHECK(c.odometry.translation_sigma == 0.0);
  CHECK(c.physics_substeps == 4);
}

TEST_CASE("sim config errors name the file, the line and the key", "[unit]") {
  try {
    parse_sim_config("[sim]\nphysics_substeps = 4\n[sim.sonar]\nrays = 7\nsigma = 0.1\n", "robot.toml");
    FAIL("no error");
  } catch (const hal::io::ConfigError& e) {
    CHECK(e.line() == 5);
    CHECK_THAT(e.what(), Catch::Contains("robot.toml:5") && Catch::Contains("sigma"));
  }
  try {
    parse_sim_config("[sim]\n[sim.odometry]\n\ntranslation_scale = 2.0\n", "robot.toml");
    FAIL("no error");
  } catch (const hal::io::ConfigError& e) {
    CHECK(e.line() == 4);
    CHECK_THAT(e.what(), Catch::Contains("translation_scale") && Catch::Contains("out of range"));
  }
  CHECK_THROWS_AS(parse_sim_config("name = 'x'\n", "robot.toml"), hal::io::ConfigError);
  CHECK_THROWS_WITH(parse_sim_config("[sim]\nphysics_substeps = 0\n", "robot.toml"),
                    Catch::Contains("physics_substeps"));
}
