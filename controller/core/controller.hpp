// The MAGELLAN controller (DESIGN.md section 3): a deterministic, fixed-memory state machine
// advanced by tick() once per control period. Commands enter through a fixed-capacity inbox,
// events leave through a fixed-capacity outbox; the host drains the outbox after each tick.
//
// What it does so far: odometry, go-to-pose, sweeps (paper 3.1), teaching room viewpoints and
// places, place recognition as a job sliced across ticks (paper 2.3), and continuous
// localization with short-term grids while the robot is idle or driving (paper 2.4).
#pragma once

#include <cstdint>

#include "controller/core/fixed_queue.hpp"
#include "controller/core/goto_pose.hpp"
#include "controller/core/messages.hpp"
#include "controller/core/odometry.hpp"
#include "controller/core/options.hpp"
#include "controller/core/sweep.hpp"
#include "controller/core/world_map.hpp"
#include "controller/grid/sensor_fuser.hpp"
#include "controller/localization/localizer.hpp"
#include "controller/recognition/recognizer.hpp"
#include "hal/frames.hpp"
#include "hal/robot_config.hpp"

namespace magellan::controller::core {

enum class Activity : std::uint8_t {
  kIdle,         // waiting for a command (or driving: see Snapshot::motion)
  kSweeping,     // turret sweep in progress
  kRecognizing,  // recognition job in progress
};

enum class SweepPurpose : std::uint8_t { kRoomViewpoint, kPlace, kRecognition };

// Read-only view of the controller's state for hosts, reports and the console.
struct Snapshot {
  std::uint64_t ticks = 0;
  std::uint64_t timestamp_us = 0;
  OdometryState odometry;
  int active_room = -1;              // room whose frame the pose is in (-1: none yet)
  Activity activity = Activity::kIdle;
  MotionMode motion = MotionMode::kIdle;
  hal::Pose2 goal;
  int sweep_sets_taken = 0;          // progress of the current sweep
  int sweep_ticks = 0;               // ticks the last (or current) sweep took
  int sweep_sonar_readings = 0;      // sonar readings the last sweep held for the laser gate
  int sweep_sonar_dropped = 0;       // ... of which the laser contradicted
  std::int64_t job_work = 0;         // work units the current/last job has spent
  int job_ticks = 0;                 // ticks the current/last job has taken
  recognition::RecognitionResult last_recognition;
  std::uint64_t commands_rejected = 0;
  std::uint64_t events_dropped = 0;
  std::uint64_t bumps = 0;
  // Continuous localization (paper 2.4).
  std::uint64_t registrations_accepted = 0;
  std::uint64_t registrations_rejected = 0;
  int short_term_grids_live = 0;
  double translation_scale = 1.0;  // the encoders' translation scale learned so far
};

class Controller {
 public:
  // Validates the options (std::invalid_argument) and reserves all memory.
  Controller(const hal::RobotConfig& robot, const ControllerOptions& options);
  Controller(const Controller&) = delete;
  Controller& operator=(const Controller&) = delete;

  // Queues a command for the next tick; false when the inbox is full.
  bool submit(const Command& command);
  // Takes the oldest event; false when there is none.
  bool poll(Event& out);

  // One control period. Never throws, never allocates.
  hal::CommandFrame tick(const hal::SensorFrame& frame);

  const Snapshot& snapshot() const { return snap_; }
  const ControllerOptions& options() const { return opt_; }
  const hal::RobotConfig& robot() const { return robot_; }
  // The taught map. Hosts load stored maps through map() before the first tick (it does not
  // allocate) and read what teaching produced after the events that report it.
  const WorldMap& map() const { return map_; }
  WorldMap& map() { return map_; }
  // The grid the last recognition sweep built (valid after a kRecognized event).
  const grid::EvidenceGrid& recognition_grid() const { return scratch_grid_; }
  const recognition::Recognizer& recognizer() const { return recognizer_; }
  const localization::Localizer& localizer() const { return localizer_; }
  // Hash of everything that determines future behaviour (pose, executive state, map, queues).
  std::uint64_t state_hash() const;

 private:
  void handle(const Command& c, hal::CommandFrame& out);
  void start_sweep(SweepPurpose purpose, int target, const Command& c);
  void step_sweep(const hal::SensorFrame& frame, Velocities* v);
  // The robot in the frame of the grid the current sweep fuses into.
  grid::TurretPose sweep_pose(const OdometryState& o) const;
  void finish_sweep();
  void step_recognition();
  // Redefines the encoders to `pose` (its heading on the encoders' resolution); returns the
  // pose defined.
  hal::Pose2 define_pose(const hal::Pose2& pose, std::uint32_t id, hal::CommandFrame& out,
                         EventType type = EventType::kPoseDefined);
  void step_localization(const hal::SensorFrame& frame, hal::CommandFrame& out);
  void learn_translation_scale(const hal::Pose2& before, const hal::Pose2& after);
  void reject(const Command& c, const char* why);
  void emit(const Event& e);
  Event event(EventType type, std::uint32_t command_id) const;

  hal::RobotConfig robot_;
  ControllerOptions opt_;
  FixedQueue<Command> inbox_;
  FixedQueue<Event> outbox_;
  Odometry odometry_;
  GoToPose motion_;
  Sweep sweep_;
  grid::SensorFuser fuser_;
  grid::SonarGate sonar_gate_;  // a sweep's sonar readings, held until its laser sets are in
  WorldMap map_;
  grid::EvidenceGrid scratch_grid_;  // place being taught, or the recognition grid
  recognition::Recognizer recognizer_;
  localization::Localizer localizer_;
  struct {
    double distance = 0.0;  // odometry distance at the last accepted correction
    hal::Vec2 position;     // and the corrected position then
  } last_correction_;

  std::uint32_t goal_command_id_ = 0;
  SweepPurpose sweep_purpose_ = SweepPurpose::kRecognition;
  Command sweep_command_;           // the command the sweep serves
  int sweep_target_ = -1;           // room index for viewpoints
  hal::Pose2 sweep_frame_;          // grid frame of a place / recognition sweep (odometry)
  bool pending_apply_ = false;      // a recognition result to adopt as the pose
  hal::Pose2 applied_pose_;
  Snapshot snap_;
};

}  // namespace magellan::controller::core
