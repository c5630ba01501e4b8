// The simulator backend (DESIGN.md section 10): synchro-drive kinematics with limits,
// collisions and bumpers, odometry error, sonar cones with specular reflection, IR, laser,
// walking people, doors and furniture layouts. Seeded and deterministic. Ground truth is for
// hosts, reports and tests, never for the controller.
#pragma once

#include <cstdint>
#include <memory>
#include <string_view>
#include <vector>

#include "hal/rng.hpp"
#include "hal/robot_backend.hpp"
#include "hal/sim/sim_config.hpp"
#include "hal/sim/world.hpp"

namespace magellan::sim {

class RayIndex;

// The true state of the robot.
struct Truth {
  Pose2 pose;                 // x, y and the steering (travel) direction, world frame
  double turret_rad = 0.0;    // turret heading, world frame
  double translation_mps = 0.0;
  double steering_radps = 0.0;
  double turret_radps = 0.0;
};

struct PersonState {
  Vec2 position;
  double radius_m = 0.0;
};

struct SimStats {
  std::uint64_t ticks = 0;
  double distance_m = 0.0;             // true distance travelled
  std::uint64_t sonar_readings = 0;
  std::uint64_t specular_readings = 0; // sonar readings whose echo came over a reflected path
  std::uint64_t ir_readings = 0;
  std::uint64_t laser_readings = 0;    // laser rays
  std::uint64_t bumper_contacts = 0;   // periods that ended with a bumper pressed
};

// Which kinds of sensor the simulator computes each period.
struct SensorSwitches {
  bool sonar = true;
  bool ir = true;
  bool laser = true;
};

class Simulator final : public hal::RobotBackend {
 public:
  Simulator(World world, hal::RobotConfig robot, SimConfig config, std::uint64_t seed);
  ~Simulator() override;

  // RobotBackend
  const hal::RobotConfig& config() const override { return robot_; }
  const hal::SensorFrame& read() const override { return frame_; }
  void write(const hal::CommandFrame& command) override;
  void advance() override;
  std::uint64_t now_us() const override { return now_us_; }

  // Host controls (an operator's hands on the robot and the world).
  // Puts the robot at a true pose (picked up and set down: encoders keep their values,
  // velocities stop) and takes fresh readings.
  void place_robot(const Pose2& pose, double turret_rad);
  void set_door(std::string_view name, bool closed);  // throws std::invalid_argument if unknown
  void apply_layout(std::string_view name);            // throws std::invalid_argument if unknown
  void set_people_enabled(bool on);
  void set_sensors(SensorSwitches s) { sensors_ = s; }

  // Ground truth.
  const Truth& truth() const { return truth_; }
  const World& world() const { return world_; }
  const std::vector<PersonState>& people() const { return people_state_; }
  const SimStats& stats() const { return stats_; }
  // Encoder (odometry) pose the robot reports, for error reports.
  Pose2 encoder_pose() const;

  // Range along a ray from the world's current geometry (walls, furniture, closed doors,
  // people), for tests and tools. Returns max_range when nothing is hit.
  double cast(Vec2 origin, double angle, double max_range) const;

 private:
  void rebuild_index();
  void step_people(double dt);
  void step_robot(double dt);
  void sense();

  World world_;
  hal::RobotConfig robot_;
  SimConfig cfg_;
  hal::Rng rng_;
  hal::Rng people_rng_;
  std::unique_ptr<RayIndex> index_;
  Truth truth_;
  // Encoder state in native units is derived from these (quantised when reported).
  double enc_x_ = 0.0, enc_y_ = 0.0, enc_steer_ = 0.0, enc_turret_ = 0.0;
  hal::CommandFrame command_;
  hal::SensorFrame frame_;
  std::uint64_t now_us_ = 0;
  std::uint32_t sequence_ = 0;
  std::uint32_t bumpers_ = 0;
  bool people_enabled_ = true;
  SensorSwitches sensors_;
  struct PersonWalk;
  std::vector<PersonWalk> walks_;
  std::vector<PersonState> people_state_;
  SimStats stats_;
};

}  // namespace magellan::sim
