// Playing a log as a robot: scans at their periods, the truth beside, odometry from the truth's
// increments with the seeded noise model, encoder redefinitions honoured.
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "hal/carmen/carmen_backend.hpp"

using namespace magellan;
using hal::carmen::CarmenBackend;
using hal::carmen::CarmenBackendOptions;
using hal::carmen::CarmenLog;
using hal::carmen::LaserScan;
using hal::carmen::Record;

namespace {

// A log of scans along a curve: scan i at time t0 + 0.5 i s (or all at one time: unusable).
CarmenLog curve(int n, bool stamped) {
  std::vector<Record> r;
  for (int i = 0; i < n; ++i) {
    LaserScan s;
    s.line = i + 1;
    s.ranges.assign(181, 2.0f + 0.01f * static_cast<float>(i));
    hal::carmen::flaser_geometry(181, &s.start_rad, &s.step_rad);
    const double a = 0.1 * i;
    s.laser = s.robot = s.odometry = {3.0 * std::sin(a), 3.0 * (1.0 - std::cos(a)), a};
    s.timestamp_s = stamped ? 100.0 + 0.5 * i : 1.13486e9;
    r.push_back(s);
  }
  return hal::carmen::make_log("curve.log", r);
}

}  // namespace

TEST_CASE("carmen backend: scans come at their logged times, or paced by the motion when the times do not increase", "[unit]") {
  const CarmenLog stamped = curve(5, true), flat = curve(5, false);
  CHECK(hal::carmen::timestamps_usable(stamped));
  CHECK_FALSE(hal::carmen::timestamps_usable(flat));
  CHECK(hal::carmen::scan_schedule(stamped, 100000, {}) == std::vector<std::uint64_t>{0, 5, 10, 15, 20});
  // 0.3 m of arc between scans at 0.5 m/s: 0.6 s, 6 periods (the 0.1 rad turn takes less).
  CHECK(hal::carmen::scan_schedule(flat, 100000, {}) == std::vector<std::uint64_t>{0, 6, 12, 18, 24});
}

TEST_CASE("carmen backend: the backend plays each scan once at its period, the truth moving between them", "[unit]") {
  const CarmenLog log = curve(4, true);
  const hal::RobotConfig robot = hal::carmen::robot_config(log);
  CarmenBackend b(log, robot, {});
  std::vector<int> scans;
  std::vector<std::uint64_t> at;
  for (int t = 0; t <= 16; ++t) {
    const hal::SensorFrame& f = b.read();
    CHECK(f.sonar_fresh == 0);
    CHECK(f.ir_fresh == 0);
    if (b.scan() >= 0) {
      scans.push_back(b.scan());
      at.push_back(f.timestamp_us);
      CHECK(f.laser_count == 181);
      CHECK(f.laser_range_m[0] == log.scans[static_cast<std::size_t>(b.scan())].ranges[0]);
      CHECK(b.truth() == log.scans[static_cast<std::size_t>(b.scan())].robot);
      CHECK(f.laser_turret_rad == f.encoder_turret_rad);
    } else {
      CHECK(f.laser_count == 0);
    }
    b.write({});
    b.advance();
  }
  CHECK(scans == std::vector<int>{0, 1, 2, 3});
  CHECK(at == std::vector<std::uint64_t>{0, 500000, 1000000, 1500000});
  CHECK(b.finished());
  CHECK(b.distance_m() == Approx(3 * 2 * 3.0 * std::sin(0.05)).epsilon(1e-3));
}

TEST_CASE("carmen backend: without noise the encoders follow the corrected motion, with it they drift, the same for a seed", "[unit]") {
  const CarmenLog log = curve(30, true);
  const hal::RobotConfig robot = hal::carmen::robot_config(log);
  auto end_pose = [&](const CarmenBackendOptions& o, hal::Pose2* truth) {
    CarmenBackend b(log, robot, o);
    while (!b.finished()) b.advance();
    *truth = b.truth();
    const hal::SensorFrame& f = b.read();
    return hal::Pose2{f.encoder_x_m, f.encoder_y_m, hal::wrap_angle(f.encoder_steering_rad)};
  };
  hal::Pose2 truth;
  // The encoders start at zero; the corrected poses start at the first scan's, which is zero here.
  const hal::Pose2 exact = end_pose({}, &truth);
  CHECK(exact.x == Approx(truth.x).margin(1e-9));
  CHECK(exact.y == Approx(truth.y).margin(1e-9));
  CHECK(exact.theta == Approx(truth.theta).margin(1e-9));
  CarmenBackendOptions noisy;
  noisy.noise = *hal::carmen::odometry_noise_profile("nomad");
  noisy.seed = 7;
  const hal::Pose2 a = end_pose(noisy, &truth), again = end_pose(noisy, &truth);
  noisy.seed = 8;
  const hal::Pose2 other = end_pose(noisy, &truth);
  CHECK(a == again);
  CHECK_FALSE(a == other);
  const double off = std::hypot(a.x - truth.x, a.y - truth.y);
  CHECK(off > 0.05);  // 3 % short over 8.7 m, and slip
  CHECK(off < 1.0);
}

TEST_CASE("carmen backend: encoder redefinitions take effect at the start of the next period", "[unit]") {
  const CarmenLog log = curve(4, true);
  CarmenBackend b(log, hal::carmen::robot_config(log), {}, 1, 7000000);
  CHECK(b.scan() == 1);  // started at the second scan, its clock at 7 s
  CHECK(b.read().timestamp_us == 7000000);
  hal::CommandFrame c;
  c.define_position = true;
  c.define_x_m = 10.0;
  c.define_y_m = -2.0;
  c.define_angle = true;
  c.define_steering_rad = 1.0;
  c.define_turret_rad = 1.5;
  c.translation_mps = 5.0;  // the log goes where it went: velocities do nothing
  b.write(c);
  b.advance();
  const hal::SensorFrame& f = b.read();
  // One period of the truth's motion (a fifth of the way to the next scan) from the new pose.
  const hal::Pose2 step = log.scans[1].robot.inverse() * b.truth();
  const hal::Pose2 expect = hal::Pose2{10.0, -2.0, 1.0} * step;
  CHECK(f.encoder_x_m == Approx(expect.x));
  CHECK(f.encoder_y_m == Approx(expect.y));
  CHECK(f.encoder_steering_rad == Approx(hal::wrap_angle_positive(expect.theta)));
  CHECK(hal::wrap_angle(f.encoder_turret_rad - f.encoder_steering_rad) == Approx(0.5));
}

TEST_CASE("carmen backend: the noise profiles are the documented ones and draw three normals a period", "[unit]") {
  CHECK(hal::carmen::odometry_noise_profile("none")->translation_sigma == 0.0);
  CHECK(hal::carmen::odometry_noise_profile("nomad")->translation_scale == 0.03);
  CHECK(hal::carmen::odometry_noise_profile("rough")->rotation_drift == 0.001);
  CHECK_FALSE(hal::carmen::odometry_noise_profile("smooth"));
  // A backend refuses a noise it cannot draw.
  const CarmenLog log = curve(3, true);
  CarmenBackendOptions bad;
  bad.noise.translation_sigma = -0.1;
  CHECK_THROWS_WITH(CarmenBackend(log, hal::carmen::robot_config(log), bad),
                    "odometry noise translation_sigma = -0.100000 is out of range [0, 1)");
  bad.noise = {};
  bad.pace_mps = 0.0;
  CHECK_THROWS_WITH(CarmenBackend(log, hal::carmen::robot_config(log), bad), Catch::Contains("pace_mps"));
  hal::Rng a(3), b(3);
  hal::carmen::noisy_increment(*hal::carmen::odometry_noise_profile("nomad"), {0.1, 0.0, 0.01}, a);
  hal::carmen::noisy_increment({}, {0.0, 0.0, 0.0}, a);
  for (int i = 0; i < 6; ++i) b.normal();
  CHECK(a.next() == b.next());
}
