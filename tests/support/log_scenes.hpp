// Synthetic CARMEN logs for the tests of the log backend, the stretches of travel and the
// log runs: FLASER scans of 181 beams (1 deg from -90 deg) rendered from a Scene at given
// poses, as a real robot with a laser fixed to its base would have logged them.
#pragma once

#include <string>
#include <vector>

#include "hal/carmen/carmen_log.hpp"
#include "tests/support/match_test_scenes.hpp"

namespace magellan::test {

// One scan per pose, timestamps 0.5 s apart (or all equal, as a log that prints them too
// coarsely), the max range max_range_m (a PARAM); no wall within it reads max_range_m.
inline hal::carmen::CarmenLog scene_log(const controller::testing::Scene& scene,
                                        const std::vector<hal::Pose2>& poses, bool stamped = true,
                                        double max_range_m = 30.0) {
  std::vector<hal::carmen::Record> records;
  records.push_back(hal::carmen::Param{0, "robot_front_laser_max", std::to_string(max_range_m)});
  for (std::size_t i = 0; i < poses.size(); ++i) {
    hal::carmen::LaserScan s;
    s.line = static_cast<int>(i) + 1;
    hal::carmen::flaser_geometry(181, &s.start_rad, &s.step_rad);
    for (int k = 0; k < 181; ++k) {
      const double a = poses[i].theta + s.start_rad + k * s.step_rad;
      s.ranges.push_back(static_cast<float>(scene.cast(poses[i].translation(), hal::unit(a), max_range_m)));
    }
    s.laser = s.robot = s.odometry = poses[i];
    s.timestamp_s = stamped ? 0.5 * static_cast<double>(i) : 1.13486e9;
    records.push_back(s);
  }
  return hal::carmen::make_log("scene.log", records);
}

// Poses along a straight line from a to b (heading along it), n of them.
inline std::vector<hal::Pose2> line_poses(hal::Vec2 a, hal::Vec2 b, int n) {
  std::vector<hal::Pose2> out;
  const double heading = std::atan2(b.y - a.y, b.x - a.x);
  for (int i = 0; i < n; ++i) {
    const double f = n > 1 ? static_cast<double>(i) / (n - 1) : 0.0;
    out.push_back({a.x + f * (b.x - a.x), a.y + f * (b.y - a.y), heading});
  }
  return out;
}

// A corridor 24 m long with doors into four rooms of differing sizes, pillars and cabinets
// along its walls: not symmetric, so places along it can be told apart.
inline controller::testing::Scene test_building() {
  controller::testing::Scene s;
  auto wall = [&](double x0, double y0, double x1, double y1) { s.walls.push_back({{x0, y0}, {x1, y1}}); };
  // The corridor's walls, broken by doors: north at x -8..-7 and 0..1, south at -3..-2 and 7..8.
  wall(-12, 1, -8, 1), wall(-7, 1, 0, 1), wall(1, 1, 12, 1);
  wall(-12, -1, -3, -1), wall(-2, -1, 7, -1), wall(8, -1, 12, -1);
  wall(-12, -1, -12, 1), wall(12, -1, 12, 1);
  // The rooms: three walls each, the corridor's the fourth.
  wall(-9.5, 1, -9.5, 5), wall(-9.5, 5, -5, 5), wall(-5, 5, -5, 1);
  wall(-2, 1, -2, 4), wall(-2, 4, 3.5, 4), wall(3.5, 4, 3.5, 1);
  wall(-4, -1, -4, -4.5), wall(-4, -4.5, 1, -4.5), wall(1, -4.5, 1, -1);
  wall(6, -1, 6, -6), wall(6, -6, 9, -6), wall(9, -6, 9, -1);
  s.add_box(10.0, 0.2, 11.0, 0.8);
  // Pillars and cabinets along the walls at uneven spacing, as real corridors have.
  s.add_box(-10.6, 0.6, -10.2, 1.0), s.add_box(-6.1, -1.0, -5.5, -0.7), s.add_box(-3.9, 0.7, -3.6, 1.0);
  s.add_box(-0.6, -1.0, -0.3, -0.6), s.add_box(2.2, 0.5, 3.0, 1.0), s.add_box(4.6, -1.0, 4.9, -0.8);
  s.add_box(8.9, 0.8, 9.5, 1.0);
  return s;
}

}  // namespace magellan::test
