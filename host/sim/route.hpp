// The route walker of `magellan localize`: legs from place to place over the world's links
// (through doorways), with detours to random clear points of a room in between. It plans with
// the simulated world (an operator's eye), never with what the controller believes.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "hal/geometry.hpp"
#include "hal/rng.hpp"
#include "hal/sim/world.hpp"

namespace magellan::host::sim {

// A goal of the drive: a world point and, when reaching it crosses into another room, the
// room to announce on arrival.
struct Leg {
  hal::Vec2 to;
  std::string enter_room;  // empty: same room
};

class Route {
 public:
  // Half the width of the clear corridor a random leg needs.
  static constexpr double kLegHalfWidth_m = 0.45;

  Route(const hal::sim::World& w, const hal::sim::Layout* layout, std::uint64_t seed);

  // Whether the straight leg a -> b has kLegHalfWidth_m of clearance.
  bool clear(hal::Vec2 a, hal::Vec2 b) const;
  // The place nearest p in `room` reachable by a clear straight leg (or nearest at all).
  int nearest_place(hal::Vec2 p, const std::string& room) const;
  // Appends the legs from place `at` onwards; returns the place the legs end at.
  int plan(int at, std::vector<Leg>& legs);

 private:
  // A detour from place p to a random clear point of its room and back to the nearest place;
  // -1 when none was found.
  int detour(const hal::sim::Place& p, std::vector<Leg>& legs);

  const hal::sim::World& w_;
  std::vector<hal::Segment> solids_;
  hal::Rng rng_;
};

}  // namespace magellan::host::sim
