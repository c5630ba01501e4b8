// What enters the controller (commands, through the inbox) and what leaves it (events,
// through the outbox). Plain data with inline names: no allocation when queued.
#pragma once

#include <cstdint>

#include "controller/core/fixed_string.hpp"
#include "hal/geometry.hpp"

namespace magellan::controller::core {

enum class CommandType : std::uint8_t {
  kGoToPose,  // drive to pose (room frame); heading used when use_heading
  kStop,      // stop and drop the current motion goal
  kSetPose,   // the pose is now `pose` (an operator's word, or a recognition result)
};

struct Command {
  CommandType type = CommandType::kStop;
  hal::Pose2 pose;           // kGoToPose target / kSetPose value (m, rad; room frame)
  bool use_heading = false;  // kGoToPose: also turn to pose.theta on arrival
  std::uint32_t id = 0;      // echoed in the events this command causes
  Name name;                 // a room or place name where the command needs one
};

enum class EventType : std::uint8_t {
  kGoalReached,   // a kGoToPose finished within tolerance
  kGoalFailed,    // a kGoToPose gave up (time-out)
  kBumped,        // a bumper was pressed; the robot backed off
  kPoseDefined,   // encoders were redefined (kSetPose or a correction)
  kCommandRejected,  // a command was malformed or the controller could not take it
  kOutboxOverflow,   // events were dropped because the host did not drain the outbox
};

struct Event {
  EventType type = EventType::kGoalReached;
  std::uint64_t timestamp_us = 0;
  std::uint32_t command_id = 0;
  hal::Pose2 pose;   // the pose the event refers to (room frame)
  double value = 0;  // event-specific figure (e.g. count of dropped events)
  Name name;
};

}  // namespace magellan::controller::core
