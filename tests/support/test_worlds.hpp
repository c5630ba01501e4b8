// The test worlds: fixed ones are world files under tests/data/worlds/, loaded with
// fixture_world(); what a file cannot say is built here in code -- worlds made from a
// number (wall_world, box_world), and worlds without rooms (a world file needs at least one
// room with the start inside it) -- with the helpers that build them (test_buildings.hpp
// has the generated floor plan).
#pragma once

#include <initializer_list>
#include <string>
#include <vector>

#include "hal/sim/world.hpp"

#ifndef MAGELLAN_SOURCE_DIR
#error "tests/support needs MAGELLAN_SOURCE_DIR, the source root (a compile definition of magellan_test_support)"
#endif

namespace magellan::hal::sim::test {

// A fixed test world, from tests/data/worlds/<name>.toml (e.g. "three_rooms").
inline World fixture_world(const std::string& name) {
  return load_world(std::string(MAGELLAN_SOURCE_DIR) + "/tests/data/worlds/" + name + ".toml");
}

inline void add_polyline(World& w, std::initializer_list<Vec2> pts, bool closed = false) {
  const std::vector<Vec2> p(pts);
  for (std::size_t i = 0; i + 1 < p.size(); ++i) w.walls.push_back({p[i], p[i + 1]});
  if (closed && p.size() > 2) w.walls.push_back({p.back(), p.front()});
}

// A rectangle of walls [x0, x1] x [y0, y1].
inline void add_box(World& w, double x0, double y0, double x1, double y1) {
  add_polyline(w, {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}, true);
}

// Nothing at all: every ray reads max range.
inline World empty_world() {
  World w;
  w.name = "empty";
  return w;
}

// One long wall x = wall_x from y = -half_length to +half_length; the robot starts at the
// origin looking along +x (straight at the wall).
inline World wall_world(double wall_x, double half_length = 20.0) {
  World w;
  w.name = "wall";
  w.walls.push_back({{wall_x, -half_length}, {wall_x, half_length}});
  return w;
}

// A closed rectangular room [0, sx] x [0, sy]; the robot starts in the middle.
inline World box_world(double sx, double sy) {
  World w;
  w.name = "box";
  add_box(w, 0, 0, sx, sy);
  w.start = {0.5 * sx, 0.5 * sy, 0.0};
  return w;
}

// Two rooms joined by a 1.2 m doorway at x = 5, y in [1.4, 2.6]; the door "gate" spans it.
inline World door_world(bool closed) {
  World w;
  w.name = "door";
  add_box(w, 0, 0, 10, 4);
  w.walls.push_back({{5, 0}, {5, 1.4}});
  w.walls.push_back({{5, 2.6}, {5, 4}});
  Door d;
  d.name = "gate";
  d.span = {{5, 1.4}, {5, 2.6}};
  d.closed = closed;
  w.doors.push_back(d);
  w.start = {3.0, 2.0, 0.0};
  return w;
}

}  // namespace magellan::hal::sim::test
