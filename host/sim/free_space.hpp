// The simulated world's free space as a grid, for the figures a navigation run is judged by:
// the shortest collision-free route between two points (the robot's disc kept a margin clear
// of walls, closed doors and furniture) and whether the robot touches anything now (walls,
// furniture, closed doors or people: the simulator's truth, not the bumpers).
#pragma once

#include <vector>

#include "hal/geometry.hpp"
#include "hal/sim/simulator.hpp"

namespace magellan::host::sim {

class FreeSpace {
 public:
  // The world's geometry as the simulator has it now (layout, doors); cells of cell_m.
  FreeSpace(const hal::sim::World& world, double radius_m, double margin_m, double cell_m = 0.05);

  // Length of the shortest 8-connected route through cells whose clearance is at least
  // radius + margin (the start and goal cells may be nearer); negative when there is none.
  double shortest_m(hal::Vec2 from, hal::Vec2 to) const;

 private:
  int cell(hal::Vec2 p) const;

  double cell_m_;
  hal::Vec2 origin_;
  int w_ = 0, h_ = 0;
  std::vector<bool> free_;
};

// Counts contacts of the robot's disc with the world (a contact that lasts is one).
class ContactWatch {
 public:
  explicit ContactWatch(double radius_m) : radius_m_(radius_m) {}
  // The geometry changed (a door, a layout).
  void rebuild(const hal::sim::World& world);
  // One period: true while touching.
  bool step(const hal::sim::Simulator& sim);
  int contacts() const { return contacts_; }

 private:
  double radius_m_;
  std::vector<hal::Segment> solids_;
  bool touching_ = false;
  int contacts_ = 0;
};

}  // namespace magellan::host::sim
