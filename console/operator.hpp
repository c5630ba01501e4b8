// What an operator can do from the console: every action a window or a script line takes goes
// through this interface. Actions on the robot become commands in the controller's inbox;
// actions on the simulated world (kidnap, doors, furniture, people) are the operator's hands
// on the simulator; the controller has no command to forget a place or a link, so those are
// removed from the database and the controller is reloaded from it.
//
// An action that submits commands returns the id of the last one (the one whose answer ends
// the action; see CommandState), or 0 when nothing was submitted (no robot, a full inbox, an
// argument refused before it reached the controller: the journal says why).
#pragma once

#include <cstdint>
#include <string>

#include "console/rate.hpp"
#include "controller/core/messages.hpp"
#include "hal/geometry.hpp"

namespace magellan::console {

// Where a command stands, from the events that answered it.
enum class CommandState {
  kUnknown,   // never submitted by this session, or forgotten
  kPending,   // queued or in progress
  kDone,      // answered by the event that ends it (GoalReached, PlaceTaught, ...)
  kFailed,    // refused, or ended badly (GoalFailed, SweepFailed, dropped by a reload)
};

class Operator {
 public:
  virtual ~Operator() = default;

  // Any command, as it is.
  virtual std::uint32_t submit(const controller::core::Command& c) = 0;
  // Drive to a world pose (converted into the active room's frame with the world's room
  // frames); with heading, turn to pose.theta on arrival.
  virtual std::uint32_t drive_to(const hal::Pose2& world_pose, bool heading) = 0;
  // Drive forward (negative: back) and turn, relative to the pose the robot believes.
  virtual std::uint32_t drive_by(double forward_m, double turn_rad) = 0;
  virtual std::uint32_t stop() = 0;
  // Sweep here into room `room`'s grid, or into a new place grid. With tell_pose the operator
  // first tells the controller the true pose in that room's frame (as the paper's operators
  // measured it; SetPose), and the transforms from the rooms it knows to that room (from the
  // world file) when the room is new to it.
  virtual std::uint32_t add_viewpoint(const std::string& room, bool tell_pose) = 0;
  virtual std::uint32_t teach_place(const std::string& name, const std::string& room, bool tell_pose) = 0;
  // A directed link (both directions with both_ways).
  virtual std::uint32_t link(const std::string& from, const std::string& to, double confidence,
                             bool both_ways) = 0;
  // Sweep and recognize over 360 deg; with apply, a recognized answer becomes the pose.
  virtual std::uint32_t recognize(bool apply) = 0;
  // Navigation over the place network (NavigateTo): the robot recognizes where it stands,
  // plans and traverses link by link; the action ends with NavigationFinished.
  virtual std::uint32_t navigate(const std::string& place) = 0;
  virtual std::uint32_t cancel_navigation() = 0;
  // Stop, recognize globally and go on from the answer (RecognizeNow).
  virtual std::uint32_t recognize_now() = 0;
  // Removed from the database, then the controller reloads the map with the pose it had.
  // False (and the journal says why) when the robot is busy or the file has no such thing.
  virtual bool delete_place(const std::string& name) = 0;
  virtual bool delete_link(const std::string& from, const std::string& to) = 0;

  // The simulated world.
  virtual void kidnap(const hal::Pose2& world_pose) = 0;  // moved without telling the robot
  // False (and the journal says why) when the world has no such door or layout.
  virtual bool set_door(const std::string& name, bool closed) = 0;
  virtual bool apply_layout(const std::string& name) = 0;  // empty: the furniture as built
  virtual void set_people(bool on) = 0;

  // Running.
  virtual void set_rate(Rate r) = 0;
  virtual void step_once() = 0;  // one tick on the next frame (at any rate)
};

}  // namespace magellan::console
