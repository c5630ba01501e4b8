// Fuses a whole SensorFrame into an evidence grid (paper 2.2.1: every sensor, one grid) using
// the robot's sensor layout: sonar and IR i look along turret + sonar_angle(i) / ir_angle(i)
// from the turret ring, the laser's rays fan out around the turret heading at which its scan
// was taken, from an emitter mount_offset ahead of the robot centre.
#pragma once

#include "controller/grid/evidence_grid.hpp"
#include "controller/grid/ir_model.hpp"
#include "controller/grid/laser_model.hpp"
#include "controller/grid/sensor_mask.hpp"
#include "controller/grid/sonar_gate.hpp"
#include "controller/grid/sonar_model.hpp"
#include "hal/frames.hpp"
#include "hal/robot_config.hpp"

namespace magellan::controller::grid {

struct SensorFuserOptions {
  bool use_sonar = true;  // fuse fresh sonar readings
  bool use_ir = true;     // fuse fresh IR readings
  bool use_laser = true;  // fuse the laser scan when the frame carries one
  SonarModelOptions sonar;
  IrModelOptions ir;
  LaserModelOptions laser;
};

// Limits of every field (base::OptionCheck).
void check(const SensorFuserOptions& o, const base::OptionCheck& c);

// Where the robot is in the grid frame when the frame's readings were taken. The turret
// heading is explicit because sonar, IR and laser are on the turret, which turns independently
// of the base.
struct TurretPose {
  double x_m = 0.0;  // robot centre in the grid frame
  double y_m = 0.0;
  double turret_rad = 0.0;  // turret heading in the grid frame (matching encoder_turret_rad)
};

struct FuseCounts {
  int sonar = 0;  // readings fused
  int ir = 0;
  int laser = 0;  // rays fused
  int cells = 0;  // cell updates
};

class SensorFuser {
 public:
  // Throws std::invalid_argument when a model's options are invalid.
  SensorFuser(const SensorFuserOptions& options, const hal::RobotConfig& robot);

  // Fuses every fresh reading of `frame`. The laser heading is pose.turret_rad plus the turret
  // motion between the scan and the frame (laser_turret_rad - encoder_turret_rad, both encoder
  // frame). Sonar and IR ranges are measured from the transducer on the turret ring, laser
  // ranges from the emitter. Performs no allocation.
  // With a gate (sweeps), sonar readings are held in it instead of fused, and laser rays are
  // also reported to it; gate->fuse() fuses the sonar readings once the laser sets are in.
  FuseCounts fuse(EvidenceGrid& grid, const TurretPose& pose, const hal::SensorFrame& frame,
                  SonarGate* gate = nullptr) const;

  // Leaves out the readings `mask` marks from every later fuse() (null: none); the mask is
  // owned by the caller and read at each fuse().
  void exclude(const SensorMask* mask) { mask_ = mask; }

  const SonarModel& sonar() const { return sonar_; }
  const IrModel& ir() const { return ir_; }
  const LaserModel& laser() const { return laser_; }
  // Pose of sonar / IR i, and of laser ray k of an n-ray scan whose centre ray points along
  // `laser_heading_rad`, all in the grid frame.
  hal::Pose2 sonar_pose(const TurretPose& pose, int i) const;
  hal::Pose2 ir_pose(const TurretPose& pose, int i) const;
  hal::Pose2 laser_ray_pose(const TurretPose& pose, double laser_heading_rad, int k, int n) const;

 private:
  SensorFuserOptions options_;
  hal::SonarConfig sonar_config_;
  hal::IrConfig ir_config_;
  hal::LaserConfig laser_config_;
  SonarModel sonar_;
  IrModel ir_;
  LaserModel laser_;
  const SensorMask* mask_ = nullptr;
};

}  // namespace magellan::controller::grid
