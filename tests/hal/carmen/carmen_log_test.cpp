// A whole log in memory: the robot poses, the laser's geometry as the HAL carries it, the
// robot the log describes.
#include <catch2/catch.hpp>

#include <string>
#include <vector>

#include "hal/carmen/carmen_log.hpp"
#include "hal/io/config_error.hpp"

using namespace magellan;
using hal::carmen::CarmenLog;
using hal::carmen::LaserScan;
using hal::carmen::Record;

namespace {

std::string data(const std::string& name) { return std::string(MAGELLAN_SOURCE_DIR) + "/tests/data/carmen/" + name; }

// An FLASER scan of n beams at pose (x, 0, 0), every range r but the last at r_last.
LaserScan scan(int n, double x, float r, float r_last, int line) {
  LaserScan s;
  s.line = line;
  s.ranges.assign(static_cast<std::size_t>(n), r);
  s.ranges.back() = r_last;
  hal::carmen::flaser_geometry(n, &s.start_rad, &s.step_rad);
  s.laser = s.robot = s.odometry = {x, 0.0, 0.0};
  s.timestamp_s = x;
  return s;
}

}  // namespace

TEST_CASE("carmen log: an FLASER log: robot poses behind the laser by the front laser offset, its max range the largest reading", "[unit]") {
  const CarmenLog log = hal::carmen::read_log(data("flaser.log"));
  REQUIRE(log.scans.size() == 3);
  CHECK(log.odometry.size() == 2);
  CHECK(log.lines == 13);
  CHECK_FALSE(log.truncated);
  REQUIRE(log.param("robot_width") != nullptr);
  CHECK(*log.param("robot_width") == "0.5");
  CHECK(log.param("nothing") == nullptr);
  // Laser at (2.0, 0.5) facing +y: the robot is 0.25 m behind it.
  CHECK(log.scans[2].robot.x == Approx(2.0));
  CHECK(log.scans[2].robot.y == Approx(0.25));
  CHECK(log.laser.beams == 5);
  CHECK(log.laser.rays == 5);
  CHECK(log.laser.stride == 1);
  CHECK(log.laser.max_range_m == 50.0);
  CHECK(log.laser.mount_offset_m == Approx(0.25));  // the laser ahead of the robot centre
}

TEST_CASE("carmen log: the logged robot: a laser fixed to the base with the log's geometry, no sonar, no IR", "[unit]") {
  std::vector<Record> r;
  r.push_back(scan(180, 0.0, 3.0f, 81.91f, 1));
  r.push_back(scan(180, 1.0, 4.0f, 5.0f, 2));
  r.push_back(hal::carmen::Param{3, "robot_front_laser_max", "50"});
  const CarmenLog log = hal::carmen::make_log("t.log", r);
  // 180 beams at 1 deg from -90 deg: the arc is 179 deg, centred half a degree right of ahead.
  const hal::RobotConfig c = hal::carmen::robot_config(log);
  CHECK(c.sonar.count == 0);
  CHECK(c.ir.count == 0);
  CHECK(c.laser.rays == 180);
  CHECK(hal::rad_to_deg(c.laser.arc_rad) == Approx(179.0));
  CHECK(hal::rad_to_deg(c.laser.centre_rad) == Approx(-0.5));
  CHECK(hal::rad_to_deg(c.laser_angle(0)) == Approx(-90.0));
  CHECK(hal::rad_to_deg(c.laser_angle(179)) == Approx(89.0));
  // The largest reading would be 81.91 (no return); the PARAM says 50.
  CHECK(c.laser.max_range_m == 50.0);
  CHECK(c.base.max_turret_radps == c.base.max_steering_radps);
}

TEST_CASE("carmen log: scans of more beams than a frame carries are thinned to every k-th beam", "[unit]") {
  const CarmenLog log = hal::carmen::make_log("t.log", {scan(721, 0.0, 2.0f, 3.0f, 1)});
  CHECK(log.laser.stride == 2);
  CHECK(log.laser.rays == 361);
  const hal::RobotConfig c = hal::carmen::robot_config(log);
  CHECK(hal::rad_to_deg(c.laser.arc_rad) == Approx(180.0));
  CHECK(hal::rad_to_deg(c.laser.centre_rad) == Approx(0.0).margin(1e-9));
}

TEST_CASE("carmen log: a ROBOTLASER1 log states its max range and the laser's place on the robot", "[unit]") {
  const CarmenLog log = hal::carmen::read_log(data("robotlaser.log"));
  CHECK(log.laser.max_range_m == 20.0);
  CHECK(log.laser.mount_offset_m == Approx(0.2));
  const hal::RobotConfig c = hal::carmen::robot_config(log);
  CHECK(c.laser.mount_offset_m == Approx(0.2));
  CHECK(c.laser.rays == 3);
  CHECK(c.laser.arc_rad == Approx(1.0));
  CHECK(c.laser.centre_rad == Approx(0.0));
}

TEST_CASE("carmen log: a log without scans, or whose scans change geometry, is refused with the line", "[unit]") {
  CHECK_THROWS_WITH(hal::carmen::make_log("t.log", {hal::carmen::Param{1, "a", "b"}}),
                    "t.log: the log has no FLASER or ROBOTLASER1 scans");
  CHECK_THROWS_WITH(hal::carmen::make_log("t.log", {scan(180, 0.0, 1.0f, 1.0f, 4), scan(361, 1.0, 1.0f, 1.0f, 9)}),
                    Catch::StartsWith("t.log:9: the scan's geometry (361 beams) differs from the first scan's (line 4"));
}
