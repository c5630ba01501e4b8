#include <catch2/catch.hpp>

#include <cmath>

#include "controller/motion/still_check.hpp"
#include "hal/io/robot_config_file.hpp"
#include "hal/robot_config.hpp"

using namespace magellan;
using controller::motion::StillCheck;
using controller::motion::StillCheckOptions;
using controller::motion::StillVerdict;

namespace {

const hal::RobotConfig& robot() {
  static const hal::RobotConfig r = hal::io::default_robot_config();
  return r;
}

// The ranges a still robot reads at bearing slot j of the world (a room of varied walls).
float world_range(int j) { return static_cast<float>(1.0 + 0.37 * ((j * 7) % 11)); }

// A frame with the turret turned by `steps` sonar spacings: sonar i looks along slot i + steps.
hal::SensorFrame frame_turned(int steps, float (*range)(int)) {
  hal::SensorFrame f;
  const int n = robot().sonar.count;
  for (int i = 0; i < n; ++i) f.sonar_range_m[static_cast<std::size_t>(i)] = range(((i + steps) % n + n) % n);
  f.sonar_fresh = 0xFFFF;
  return f;
}

double turret_at(int steps) { return steps * robot().sonar.spacing_rad; }

}  // namespace

TEST_CASE("a still base agrees with its first set wherever the turret's bearings line up", "[unit]") {
  StillCheck c(StillCheckOptions{}, robot());
  c.begin(frame_turned(0, world_range), turret_at(0));
  for (int k : {1, 4, 8, 12, 16}) {
    CHECK(c.compare(frame_turned(k, world_range), turret_at(k)) == StillVerdict::kStill);
    CHECK(c.last_agreement() == Approx(1.0));
  }
  // Between the sonar bearings nothing lines up, and nothing is decided.
  CHECK(c.compare(frame_turned(0, world_range), turret_at(0) + 0.1) == StillVerdict::kUnchecked);
}

TEST_CASE("a base carried elsewhere during the sweep is found at the next aligned set", "[unit]") {
  StillCheck c(StillCheckOptions{}, robot());
  c.begin(frame_turned(0, world_range), turret_at(0));
  REQUIRE(c.compare(frame_turned(4, world_range), turret_at(4)) == StillVerdict::kStill);
  // Another room: every wall at another distance.
  const auto elsewhere = [](int j) { return static_cast<float>(0.6 + 0.53 * ((j * 5 + 3) % 9)); };
  CHECK(c.compare(frame_turned(8, elsewhere), turret_at(8)) == StillVerdict::kMoved);
  CHECK(c.last_agreement() < StillCheckOptions{}.min_agreement);
  CHECK(c.lowest_agreement() == c.last_agreement());
}

TEST_CASE("people in some beams, or against the robot, do not make a still base moved", "[unit]") {
  StillCheck c(StillCheckOptions{}, robot());
  // Someone touching the robot when the sweep starts: those beams read the minimum range and
  // are left out, not counted as disagreeing.
  hal::SensorFrame first = frame_turned(0, world_range);
  for (int i : {0, 1, 15}) first.sonar_range_m[static_cast<std::size_t>(i)] = static_cast<float>(robot().sonar.min_range_m);
  c.begin(first, turret_at(0));
  // A quarter turn later a person 0.8 m away blocks three beams, and two echoes came and went.
  hal::SensorFrame later = frame_turned(4, world_range);
  for (int i : {5, 6, 7}) later.sonar_range_m[static_cast<std::size_t>(i)] = 0.8f;
  for (int i : {10, 11}) later.sonar_range_m[static_cast<std::size_t>(i)] = static_cast<float>(robot().sonar.max_range_m);
  CHECK(c.compare(later, turret_at(4)) == StillVerdict::kStill);
  CHECK(c.last_agreement() == Approx(9.0 / 13.0));  // 13 beams compared, the person's 3 and an echo differ
  // The next snapshot is spoilt more against the first, but agrees with the one before it.
  hal::SensorFrame third = frame_turned(8, world_range);
  for (int i : {1, 2, 3}) third.sonar_range_m[static_cast<std::size_t>(i)] = 0.8f;
  CHECK(c.compare(third, turret_at(8)) == StillVerdict::kStill);
}

TEST_CASE("the laser is one beam of the comparison, at the first set's heading only", "[unit]") {
  const hal::RobotConfig& r = robot();
  REQUIRE(r.laser.rays > 0);
  StillCheckOptions o;
  o.min_beams = 1;
  StillCheck c(o, r);
  hal::SensorFrame f = frame_turned(0, world_range);
  f.sonar_fresh = 0;  // the laser alone
  f.laser_count = static_cast<std::uint16_t>(r.laser.rays);
  for (int i = 0; i < r.laser.rays; ++i) f.laser_range_m[static_cast<std::size_t>(i)] = 2.5f;
  f.laser_turret_rad = 0.0;
  c.begin(f, 0.0);
  hal::SensorFrame g = f;
  for (int i = 0; i < r.laser.rays / 2; ++i) g.laser_range_m[static_cast<std::size_t>(i)] = 4.0f;
  REQUIRE(c.compare(g, 0.0) == StillVerdict::kStill);
  CHECK(c.last_agreement() == Approx(static_cast<double>(r.laser.rays - r.laser.rays / 2) / r.laser.rays));
  // Turned a quarter, the laser looks elsewhere and is not compared.
  g.laser_turret_rad = turret_at(4);
  CHECK(c.compare(g, turret_at(4)) == StillVerdict::kUnchecked);
}

TEST_CASE("the check can be switched off", "[unit]") {
  StillCheckOptions o;
  o.enabled = false;
  StillCheck c(o, robot());
  c.begin(frame_turned(0, world_range), 0.0);
  const auto elsewhere = [](int j) { return static_cast<float>(0.6 + 0.53 * ((j * 5 + 3) % 9)); };
  CHECK(c.compare(frame_turned(4, elsewhere), turret_at(4)) == StillVerdict::kUnchecked);
}
