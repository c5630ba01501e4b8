// Where each room of the map lies in one drawing plane, so places of different rooms can be
// drawn together: with a world, the world file's room frames (the plane is the world frame);
// without one, the map's own room transforms composed outwards from its first room, and rooms
// the transforms do not reach set beside the others, a room grid's width apart.
#pragma once

#include <vector>

#include "controller/map/world_map.hpp"
#include "hal/geometry.hpp"
#include "hal/sim/world.hpp"

namespace magellan::console {

class RoomFrames {
 public:
  RoomFrames(const controller::map::WorldMap& map, const hal::sim::World* world);
  // The pose of a room's frame in the plane.
  const hal::Pose2& operator[](controller::map::RoomId r) const { return frames_[r.slot()]; }
  hal::Pose2 to_plane(controller::map::RoomId r, const hal::Pose2& in_room) const {
    return frames_[r.slot()] * in_room;
  }
  bool from_world() const { return from_world_; }

 private:
  std::vector<hal::Pose2> frames_;
  bool from_world_ = false;
};

}  // namespace magellan::console
