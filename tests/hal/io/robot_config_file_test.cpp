#include <catch2/catch.hpp>

#include "hal/geometry.hpp"
#include "hal/io/config_error.hpp"
#include "hal/io/robot_config_file.hpp"
#include "hal/robot_config.hpp"

using namespace magellan::hal;
using namespace magellan::hal::io;

TEST_CASE("the built-in Nomad 200 configuration loads with spec-sheet values", "[unit]") {
  const RobotConfig c = default_robot_config();
  CHECK(c.period_us == 100000);
  CHECK(c.sonar.count == 16);
  CHECK(c.ir.count == 16);
  CHECK(c.sonar.spacing_rad == Approx(deg_to_rad(22.5)));
  CHECK(c.sonar.max_range_m == Approx(6.477));
  CHECK(c.ir.max_range_m == Approx(0.6096));
  CHECK(c.laser.rays <= kMaxLaserRays);
  CHECK(c.laser.arc_rad == Approx(deg_to_rad(10.0)));
  CHECK(c.laser_angle(0) == Approx(-deg_to_rad(5.0)));
  CHECK(c.laser_angle(c.laser.rays - 1) == Approx(deg_to_rad(5.0)));
  CHECK(c.base.radius_m > 0.2);
}

namespace {
std::string config_with(const std::string& sonar_body) {
  return "name = \"t\"\n"
         "[base]\nradius_m = 0.2\nmax_translation_mps = 0.5\nmax_translation_accel = 0.5\n"
         "max_steering_dps = 45\nmax_steering_accel_dps2 = 90\nmax_turret_dps = 45\n"
         "max_turret_accel_dps2 = 90\nbumper_segments = 8\n"
         "[sonar]\n" + sonar_body +
         "[ir]\ncount = 16\nfirst_angle_deg = 0\nspacing_deg = 22.5\nmount_radius_m = 0.2\n"
         "max_range_m = 0.6\nbeam_deg = 5\n"
         "[laser]\nrays = 11\narc_deg = 10\nmount_offset_m = 0.1\nmin_range_m = 0.3\nmax_range_m = 8\n";
}
const std::string kGoodSonar =
    "count = 16\nfirst_angle_deg = 0\nspacing_deg = 22.5\nmount_radius_m = 0.2\n"
    "min_range_m = 0.15\nmax_range_m = 6.4\ncone_deg = 25\n";
}  // namespace

TEST_CASE("robot configuration errors name file, line and key", "[unit]") {
  REQUIRE_NOTHROW(parse_robot_config(config_with(kGoodSonar), "robot.toml"));

  // Sonar table starts on line 11; cone_deg is its 7th key (line 18).
  std::string bad = kGoodSonar;
  bad.replace(bad.find("cone_deg = 25"), 13, "cone_deg = \"wide\"");
  try {
    parse_robot_config(config_with(bad), "robot.toml");
    FAIL("expected a ConfigError");
  } catch (const ConfigError& e) {
    CHECK(e.file() == "robot.toml");
    CHECK(e.line() == 18);
    CHECK_THAT(e.what(), Catch::Contains("cone_deg") && Catch::Contains("number"));
  }

  std::string missing = kGoodSonar;
  missing.erase(missing.find("max_range_m"), std::string("max_range_m = 6.4\n").size());
  try {
    parse_robot_config(config_with(missing), "robot.toml");
    FAIL("expected a ConfigError");
  } catch (const ConfigError& e) {
    CHECK(e.line() == 11);
    CHECK_THAT(e.what(), Catch::Contains("missing key 'max_range_m'"));
  }

  std::string out_of_range = kGoodSonar;
  out_of_range.replace(out_of_range.find("count = 16"), 10, "count = 99");
  CHECK_THROWS_WITH(parse_robot_config(config_with(out_of_range), "robot.toml"),
                    Catch::Contains("robot.toml:12") && Catch::Contains("out of range"));

  CHECK_THROWS_WITH(parse_robot_config("name = [", "broken.toml"),
                    Catch::Contains("broken.toml:1") && Catch::Contains("syntax"));
  CHECK_THROWS_WITH(load_robot_config("/nonexistent/robot.toml"),
                    Catch::Contains("/nonexistent/robot.toml") && Catch::Contains("cannot open"));
}
