// The simulator backend (docs/worlds.md): synchro-drive kinematics with limits,
// collisions and bumpers, odometry error, sonar cones with specular reflection, IR, laser,
// walking people, doors and furniture layouts. Seeded and deterministic. Ground truth is for
// hosts, reports and tests, never for the controller.
//
// One period (advance): encoder definitions from the last command take effect; then in
// physics_substeps equal substeps people walk (a person who would walk into the robot waits)
// and the robot moves: commanded velocities (quantised through the native 0.1 in / 0.1 deg
// layer, clamped to the limits) are approached under the acceleration limits, translation
// goes along the steering heading, the turret turns at its own rate; the encoders integrate
// this ideal motion, the truth the same motion with the odometry error of SimConfig. A move
// that would overlap a wall, furniture, a closed door or a person stops at the contact,
// translation drops to 0 and the encoders do not count the blocked part (the wheels stall).
// Then the readings are taken at the true pose, as native readings converted for the HAL.
//
// The encoders start at zero (x, y, steering, turret), as on a robot just switched on: the
// encoder frame is the start pose, so the controller learns nothing of the world frame.
//
// Bumpers: base.bumper_segments equal arcs; bit 0 is the arc centred on the steering
// heading, bits count counter-clockwise (seen from above). A bit is set when anything is
// within 2 mm of that arc at the end of the period.
#pragma once

#include <cstdint>
#include <memory>
#include <string_view>
#include <vector>

#include "hal/nomad200_units.hpp"
#include "hal/rng.hpp"
#include "hal/robot_backend.hpp"
#include "hal/sim/fault.hpp"
#include "hal/sim/person_walker.hpp"
#include "hal/sim/sim_config.hpp"
#include "hal/sim/world.hpp"

namespace magellan::hal::sim {

class RayIndex;
class SonarSim;
class IrSim;
class LaserSim;
class FaultInjector;
struct Scene;

// The true state of the robot.
struct Truth {
  Pose2 pose;                 // x, y and the steering (travel) direction, world frame
  double turret_rad = 0.0;    // turret heading, world frame
  double translation_mps = 0.0;
  double steering_radps = 0.0;
  double turret_radps = 0.0;
};

struct SimStats {
  std::uint64_t ticks = 0;
  double distance_m = 0.0;             // true distance travelled
  std::uint64_t sonar_readings = 0;
  // Sonar readings whose echo came over a reflected path, or with no echo because every ray
  // of the cone was mirrored away (see SonarEcho).
  std::uint64_t specular_readings = 0;
  std::uint64_t ir_readings = 0;
  std::uint64_t laser_readings = 0;    // laser rays
  std::uint64_t bumper_contacts = 0;   // periods that ended with a bumper pressed
  std::uint64_t collisions = 0;        // contacts begun (a period in contact after one without)
  std::uint64_t frames_lost = 0;       // periods run without a frame (frame-missing faults)
  // Person-seconds people stood still because the robot was in their way (each person waiting
  // counts), and the times one gave up and turned round: how much the robot obstructs people.
  double people_kept_waiting_s = 0.0;
  std::uint64_t people_turned_back = 0;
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
  // Puts the furniture back as the world was taught (before any apply_layout).
  void reset_layout();
  void set_sensors(SensorSwitches s) { sensors_ = s; }
  // Arms faults (docs/faults.md): their start times count from now. Replaces any armed
  // before; an empty list removes them. Throws std::invalid_argument when a fault names a
  // sensor the robot lacks.
  void inject_faults(const std::vector<Fault>& faults);

  // Ground truth.
  const Truth& truth() const { return truth_; }
  const World& world() const { return world_; }
  // Where the people are now; empty while they are switched off.
  const std::vector<PersonState>& people() const { return people_state_; }
  const SimStats& stats() const { return stats_; }
  // Bit i set when sonar i's latest reading came over a specular path (SonarReading), for a
  // console drawing the cones; the controller never sees it.
  std::uint16_t sonar_specular() const { return sonar_specular_; }
  // Encoder (odometry) pose the robot reports, for error reports.
  Pose2 encoder_pose() const;

  // Range along a ray from the world's current geometry (walls, furniture, closed doors,
  // people), for tests and tools. Returns max_range when nothing is hit.
  double cast(Vec2 origin, double angle, double max_range) const;
  // The spatial index of the current static geometry (for tools and profiling).
  const RayIndex& index() const { return *index_; }

 private:
  void rebuild_index();
  void step_people(double dt);
  void step_robot(double dt);
  void period();
  void sense();
  Scene scene() const;

  World world_;
  std::vector<Furniture> taught_furniture_;  // the arrangement before any layout
  hal::RobotConfig robot_;
  SimConfig cfg_;
  hal::Rng rng_;         // odometry error
  hal::Rng sensor_rng_;  // sensor noise and faults
  std::unique_ptr<RayIndex> index_;
  std::unique_ptr<SonarSim> sonar_;
  std::unique_ptr<IrSim> ir_;
  std::unique_ptr<LaserSim> laser_;
  std::unique_ptr<FaultInjector> faults_;  // null: no faults armed
  std::uint64_t seed_ = 0;
  Truth truth_;
  // Encoder state (ideal motion, encoder frame) in SI; quantised when reported.
  double enc_x_ = 0.0, enc_y_ = 0.0, enc_steer_ = 0.0, enc_turret_ = 0.0;
  hal::CommandFrame command_;  // quantised through the native layer
  hal::nomad200::NativeReadings native_;
  hal::SensorFrame frame_;
  std::uint64_t now_us_ = 0;
  std::uint32_t sequence_ = 0;
  std::uint32_t bumpers_ = 0;
  std::uint16_t sonar_specular_ = 0;
  bool people_enabled_ = true;
  SensorSwitches sensors_;
  std::vector<PersonWalker> walks_;
  std::vector<PersonState> people_state_;  // empty while people are switched off
  SimStats stats_;
};

}  // namespace magellan::hal::sim
