// Synthetic rooms and sensor sweeps for the grid and matching tests and the match benchmark:
// walls as segments, readings by ray casting (the sonar as the nearest echo over rays across
// its cone), fused through the real SensorFuser the way the paper's sweep does it (11 sonar
// sets at 2 deg over 22 deg, 36 laser sets at 10 deg over 360 deg).
#pragma once

#include <algorithm>
#include <vector>

#include "controller/grid/evidence_grid.hpp"
#include "controller/grid/sensor_fuser.hpp"
#include "hal/frames.hpp"
#include "hal/geometry.hpp"
#include "hal/rng.hpp"
#include "hal/robot_config.hpp"

namespace magellan::controller::testing {

struct Scene {
  std::vector<hal::Segment> walls;

  void add_box(double x0, double y0, double x1, double y1) {
    walls.push_back({{x0, y0}, {x1, y0}});
    walls.push_back({{x1, y0}, {x1, y1}});
    walls.push_back({{x1, y1}, {x0, y1}});
    walls.push_back({{x0, y1}, {x0, y0}});
  }
  // Distance to the nearest wall along a unit direction, or max_range when none is nearer.
  double cast(hal::Vec2 origin, hal::Vec2 dir, double max_range) const {
    double best = max_range;
    for (const hal::Segment& s : walls) {
      if (const auto hit = hal::intersect_ray_segment(origin, dir, s, best)) best = hit->distance;
    }
    return best;
  }
};

// A rectangular room w x h centred on the origin.
inline Scene box_room(double w, double h) {
  Scene s;
  s.add_box(-0.5 * w, -0.5 * h, 0.5 * w, 0.5 * h);
  return s;
}

// A room of random size with furniture, none of it within keep_clear_m of the origin, so that
// rooms are not symmetric and a viewpoint at the origin is free.
inline Scene random_room(hal::Rng& rng, double keep_clear_m = 1.0) {
  const double w = rng.uniform(5.0, 10.0), h = rng.uniform(4.0, 8.0);
  const double ox = rng.uniform(-0.8, 0.8), oy = rng.uniform(-0.8, 0.8);
  Scene s;
  s.add_box(ox - 0.5 * w, oy - 0.5 * h, ox + 0.5 * w, oy + 0.5 * h);
  const int boxes = 3 + static_cast<int>(rng.below(3));
  for (int placed = 0, tries = 0; placed < boxes && tries < 100; ++tries) {
    const double bw = rng.uniform(0.4, 1.4), bh = rng.uniform(0.4, 1.2);
    const double cx = rng.uniform(ox - 0.5 * w + 0.6, ox + 0.5 * w - 0.6);
    const double cy = rng.uniform(oy - 0.5 * h + 0.6, oy + 0.5 * h - 0.6);
    if (std::hypot(cx, cy) < keep_clear_m + 0.5 * std::hypot(bw, bh)) continue;
    s.add_box(cx - 0.5 * bw, cy - 0.5 * bh, cx + 0.5 * bw, cy + 0.5 * bh);
    ++placed;
  }
  return s;
}

// Sensor readings a robot at `robot` (world frame) with its turret at `turret_rad` (world)
// would get in `scene`, as a SensorFrame (every sonar and IR fresh, one laser scan taken at
// the same turret heading).
inline hal::SensorFrame render_frame(const Scene& scene, const hal::RobotConfig& robot,
                                     hal::Vec2 position, double turret_rad, bool laser) {
  hal::SensorFrame f;
  f.encoder_turret_rad = turret_rad;
  for (int i = 0; i < robot.sonar.count; ++i) {
    const double a = turret_rad + robot.sonar_angle(i);
    const hal::Vec2 o = position + hal::unit(a) * robot.sonar.mount_radius_m;
    double r = robot.sonar.max_range_m;
    for (int k = -2; k <= 2; ++k) {
      r = std::min(r, scene.cast(o, hal::unit(a + k * 0.25 * robot.sonar.cone_rad), r));
    }
    f.sonar_range_m[i] = static_cast<float>(std::max(r, robot.sonar.min_range_m));
    const hal::Vec2 io = position + hal::unit(a) * robot.ir.mount_radius_m;
    f.ir_range_m[i] = static_cast<float>(scene.cast(io, hal::unit(a), robot.ir.max_range_m));
  }
  f.sonar_fresh = f.ir_fresh = static_cast<std::uint16_t>((1u << robot.sonar.count) - 1);
  if (laser) {
    f.laser_count = static_cast<std::uint16_t>(robot.laser.rays);
    f.laser_turret_rad = turret_rad;
    const hal::Vec2 o = position + hal::unit(turret_rad) * robot.laser.mount_offset_m;
    for (int k = 0; k < robot.laser.rays; ++k) {
      const double r =
          scene.cast(o, hal::unit(turret_rad + robot.laser_angle(k)), robot.laser.max_range_m);
      f.laser_range_m[k] = static_cast<float>(r);
    }
  }
  return f;
}

// The paper's sweep (section 3.1) at `robot_world` (x, y, turret heading at the start), fused
// into `grid` whose frame is at `grid_world`.
inline void sweep(grid::EvidenceGrid& grid, const grid::SensorFuser& fuser,
                  const hal::RobotConfig& robot, const Scene& scene, const hal::Pose2& grid_world,
                  const hal::Pose2& robot_world) {
  const hal::Pose2 in_grid = grid_world.inverse() * robot_world;
  auto fuse_at = [&](double turret_offset, bool laser, bool sonar) {
    const double world_turret = robot_world.theta + turret_offset;
    hal::SensorFrame f = render_frame(scene, robot, robot_world.translation(), world_turret, laser);
    if (!sonar) f.sonar_fresh = f.ir_fresh = 0;
    fuser.fuse(grid, {in_grid.x, in_grid.y, in_grid.theta + turret_offset}, f);
  };
  for (int s = 0; s < 11; ++s) fuse_at(hal::deg_to_rad(2.0 * s), false, true);
  for (int l = 0; l < 36; ++l) fuse_at(hal::deg_to_rad(10.0 * l), true, false);
}

// A grid resampled through a known transform: out[i] = in[cell under T(c_i)], i.e. `out` is
// what `in` looks like from a frame at pose T of in's frame (so T maps out's frame into in's).
inline void resample(const grid::EvidenceGrid& in, const hal::Pose2& t, grid::EvidenceGrid& out) {
  out.clear();
  for (int y = 0; y < out.height(); ++y) {
    for (int x = 0; x < out.width(); ++x) {
      if (const auto c = in.world_to_cell(t.apply(out.cell_centre(x, y))))
        out.set_log_odds(x, y, in.log_odds(c->x, c->y));
    }
  }
}

}  // namespace magellan::controller::testing
