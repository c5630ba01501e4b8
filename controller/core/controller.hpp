// The MAGELLAN controller (DESIGN.md section 3): a deterministic, fixed-memory state machine
// advanced by tick() once per control period. Commands enter through a fixed-capacity inbox,
// events leave through a fixed-capacity outbox; the host drains the outbox after each tick.
#pragma once

#include <cstdint>

#include "controller/core/fixed_queue.hpp"
#include "controller/core/goto_pose.hpp"
#include "controller/core/messages.hpp"
#include "controller/core/odometry.hpp"
#include "controller/core/options.hpp"
#include "hal/frames.hpp"
#include "hal/robot_config.hpp"

namespace magellan::controller::core {

// Read-only view of the controller's state for hosts, reports and the console.
struct Snapshot {
  std::uint64_t ticks = 0;
  std::uint64_t timestamp_us = 0;
  OdometryState odometry;
  MotionMode motion = MotionMode::kIdle;
  hal::Pose2 goal;
  std::uint64_t commands_rejected = 0;
  std::uint64_t events_dropped = 0;
  std::uint64_t bumps = 0;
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
  // Hash of everything that determines future behaviour (pose, executive state, queues).
  std::uint64_t state_hash() const;

 private:
  void handle(const Command& c, hal::CommandFrame& out);
  void emit(EventType type, std::uint32_t command_id, const hal::Pose2& pose, double value = 0);

  hal::RobotConfig robot_;
  ControllerOptions opt_;
  FixedQueue<Command> inbox_;
  FixedQueue<Event> outbox_;
  Odometry odometry_;
  GoToPose motion_;
  std::uint32_t goal_command_id_ = 0;
  Snapshot snap_;
};

}  // namespace magellan::controller::core
