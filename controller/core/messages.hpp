// What enters the controller (commands, through the inbox) and what leaves it (events,
// through the outbox). Plain data with inline names: no allocation when queued.
#pragma once

#include <cstdint>

#include "controller/core/fixed_string.hpp"
#include "hal/geometry.hpp"

namespace magellan::controller::core {

enum class CommandType : std::uint8_t {
  kGoToPose,          // drive to pose (room frame); heading used when use_heading
  kStop,              // stop and drop the current motion goal or sweep
  kSetPose,           // the pose is now `pose` in room `name` (an operator's word)
  kAddRoomViewpoint,  // sweep here and fuse into room `name`'s grid (paper 3.1)
  kTeachPlace,        // sweep here into a new place grid `name` of room `room`
  kRecognize,         // sweep here and recognize the place (paper 2.3)
  kSetRoom,           // make room `name` active, pose transformed into its frame
};

struct Command {
  CommandType type = CommandType::kStop;
  hal::Pose2 pose;           // kGoToPose target / kSetPose value (m, rad; room frame)
  bool use_heading = false;  // kGoToPose: also turn to pose.theta on arrival;
                             // kRecognize: heading_prior_rad is known (the paper matcher
                             // starts there, the fast one searches only near it)
  double heading_prior_rad = 0.0;  // kRecognize: expected rotation relative to place grids
  bool apply = false;        // kRecognize: on success, adopt the pose and its room
  std::uint32_t id = 0;      // echoed in the events this command causes
  Name name;                 // room (kSetPose, kAddRoomViewpoint, kSetRoom) or place name
  Name room;                 // kTeachPlace: the place's room
};

enum class EventType : std::uint8_t {
  kGoalReached,      // a kGoToPose finished within tolerance
  kGoalFailed,       // a kGoToPose gave up (value 0: time-out, 1: blocked)
  kBumped,           // a bumper was pressed; the robot backed off
  kPoseDefined,      // encoders were redefined (kSetPose, recognition, a correction)
  kViewpointAdded,   // a sweep was fused into room `room`'s grid
  kPlaceTaught,      // place `place` has its grid and pose
  kRecognized,       // a recognition finished: status, place, pose, score, margin
  kRoomChanged,      // room `room` is now active
  kSweepFailed,      // the turret did not complete a sweep
  kCommandRejected,  // a command was malformed or could not be taken (name says why)
  kPoseCorrected,    // continuous localization redefined the encoders: pose is the corrected
                     // pose, value the correction at the robot (m), score / margin its match
  kRegistrationRejected,  // a mature short-term grid gave no correction: status is the
                          // localization::RegistrationStatus, name says which, score / margin
};

struct Event {
  EventType type = EventType::kGoalReached;
  std::uint64_t timestamp_us = 0;
  std::uint32_t command_id = 0;
  hal::Pose2 pose;   // the pose the event refers to (room frame)
  int room = -1;     // room index, where the event concerns one
  int place = -1;    // place index, where the event concerns one
  int status = 0;    // kRecognized: recognition::RecognitionStatus
  int score = 0;     // kRecognized: best score (cells)
  int margin = 0;    // kRecognized: lead over the runner-up (cells)
  double value = 0;  // event-specific figure
  Name name;         // what the event names (a reason for kCommandRejected)
};

}  // namespace magellan::controller::core
