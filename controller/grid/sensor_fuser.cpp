// Fusing a SensorFrame with the robot's sensor layout (paper 2.2.1).
#include "controller/grid/sensor_fuser.hpp"

#include <algorithm>

namespace magellan::controller::grid {

void check(const SensorFuserOptions& o, const base::OptionCheck& c) {
  c.nested("sonar", o.sonar);
  c.nested("ir", o.ir);
  c.nested("laser", o.laser);
}

SensorFuser::SensorFuser(const SensorFuserOptions& options, const hal::RobotConfig& robot)
    : options_(options),
      sonar_config_(robot.sonar),
      ir_config_(robot.ir),
      laser_config_(robot.laser),
      sonar_(options.sonar, robot.sonar),
      ir_(options.ir, robot.ir),
      laser_(options.laser, robot.laser) {}

hal::Pose2 SensorFuser::sonar_pose(const TurretPose& pose, int i) const {
  const double a = pose.turret_rad + sonar_config_.first_angle_rad + i * sonar_config_.spacing_rad;
  const hal::Vec2 p = hal::Vec2{pose.x_m, pose.y_m} + hal::unit(a) * sonar_config_.mount_radius_m;
  return {p.x, p.y, a};
}

hal::Pose2 SensorFuser::ir_pose(const TurretPose& pose, int i) const {
  const double a = pose.turret_rad + ir_config_.first_angle_rad + i * ir_config_.spacing_rad;
  const hal::Vec2 p = hal::Vec2{pose.x_m, pose.y_m} + hal::unit(a) * ir_config_.mount_radius_m;
  return {p.x, p.y, a};
}

hal::Pose2 SensorFuser::laser_ray_pose(const TurretPose& pose, double laser_heading_rad, int k,
                                       int n) const {
  const double heading = laser_heading_rad;
  const hal::Vec2 p =
      hal::Vec2{pose.x_m, pose.y_m} + hal::unit(heading) * laser_config_.mount_offset_m;
  // Same spread as RobotConfig::laser_angle, for the number of rays the frame carries.
  const double off = laser_config_.centre_rad +
                     (n <= 1 ? 0.0 : -0.5 * laser_config_.arc_rad + k * laser_config_.arc_rad / (n - 1));
  return {p.x, p.y, heading + off};
}

FuseCounts SensorFuser::fuse(EvidenceGrid& grid, const TurretPose& pose,
                             const hal::SensorFrame& frame, SonarGate* gate) const {
  FuseCounts n;
  if (options_.use_sonar) {
    const int count = std::min(sonar_config_.count, hal::kSonarCount);
    for (int i = 0; i < count; ++i) {
      if (!(frame.sonar_fresh & (1u << i)) || (mask_ && mask_->sonar_out(i))) continue;
      if (gate != nullptr)
        gate->hold_sonar(sonar_pose(pose, i), frame.sonar_range_m[i], i);
      else
        n.cells += sonar_.fuse(grid, sonar_pose(pose, i), frame.sonar_range_m[i]);
      ++n.sonar;
    }
  }
  if (options_.use_ir) {
    const int count = std::min(ir_config_.count, hal::kIrCount);
    for (int i = 0; i < count; ++i) {
      if (!(frame.ir_fresh & (1u << i)) || (mask_ && mask_->ir_out(i))) continue;
      n.cells += ir_.fuse(grid, ir_pose(pose, i), frame.ir_range_m[i]);
      ++n.ir;
    }
  }
  if (options_.use_laser && frame.laser_count > 0) {
    const int rays = std::min<int>(frame.laser_count, hal::kMaxLaserRays);
    // The scan was taken at laser_turret_rad; the pose's turret heading belongs to the frame's
    // encoder_turret_rad, so the difference carries the scan into the grid frame.
    const double heading =
        pose.turret_rad + hal::wrap_angle(frame.laser_turret_rad - frame.encoder_turret_rad);
    for (int k = 0; k < rays; ++k) {
      if (mask_ && mask_->laser.test(static_cast<std::size_t>(k))) continue;
      const hal::Pose2 ray = laser_ray_pose(pose, heading, k, rays);
      n.cells += laser_.fuse(grid, ray, frame.laser_range_m[k]);
      if (gate != nullptr)
        gate->add_laser(ray, frame.laser_range_m[k],
                        frame.laser_range_m[k] < laser_config_.max_range_m);
      ++n.laser;
    }
  }
  return n;
}

}  // namespace magellan::controller::grid
