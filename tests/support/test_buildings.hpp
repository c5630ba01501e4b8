// Whole buildings built in code, for the simulator tests and benchmark: a three-room lab
// with furniture and people, and a floor plan of thousands of short segments.
#pragma once

#include <algorithm>
#include <cmath>
#include <string>

#include "tests/support/test_worlds.hpp"

namespace magellan::hal::sim::test {

// A lab, a lounge and a hallway in a 14 x 10 m building: pillars, benches, desks, chairs,
// radiators, two people walking and a layout that rearranges furniture. About 270 segments.
inline World three_rooms() {
  World w;
  w.name = "three_rooms";
  // Outer walls with the doorway recesses of the building.
  add_polyline(w, {{0, 0}, {14, 0}, {14, 10}, {0, 10}}, true);
  // Lab (x < 8) to hallway (x > 8, y < 5) and lounge (x > 8, y > 5).
  add_polyline(w, {{8, 0}, {8, 2.0}});
  add_polyline(w, {{8, 3.1}, {8, 7.0}});
  add_polyline(w, {{8, 8.1}, {8, 10}});
  add_polyline(w, {{8, 5}, {10.4, 5}});
  add_polyline(w, {{11.5, 5}, {14, 5}});
  auto door = [&](std::string name, Segment s) {
    Door d;
    d.name = std::move(name);
    d.span = s;
    w.doors.push_back(d);
  };
  door("lab_hall", {{8, 2.0}, {8, 3.1}});
  door("lab_lounge", {{8, 7.0}, {8, 8.1}});
  door("hall_lounge", {{10.4, 5}, {11.5, 5}});
  // Pillars.
  add_pillar(w, {4.0, 5.5}, 0.25, 32);
  add_pillar(w, {11.0, 2.5}, 0.2, 32);
  add_pillar(w, {10.0, 6.2}, 0.2, 32);
  // Radiators along the outer walls: shallow boxes open to the wall.
  for (double x : {1.0, 3.0, 5.0, 9.5, 12.0}) {
    add_polyline(w, {{x, 0}, {x, 0.12}, {x + 1.0, 0.12}, {x + 1.0, 0}});
    add_polyline(w, {{x, 10}, {x, 9.88}, {x + 1.0, 9.88}, {x + 1.0, 10}});
  }
  // A lab bench cluttered with equipment: a zigzag outline against the west wall.
  for (int i = 0; i < 16; ++i) {
    const double y = 6.0 + 0.2 * i;
    const double depth = (i % 2) ? 0.6 : 0.75;
    w.walls.push_back({{0, y}, {depth, y}});
    w.walls.push_back({{depth, y}, {depth, y + 0.2}});
  }
  // A bookshelf of uneven books along the lounge's east wall.
  for (int i = 0; i < 20; ++i) {
    const double y = 5.5 + 0.2 * i;
    const double x = 13.7 - 0.05 * (i % 3);
    w.walls.push_back({{x, y}, {x, y + 0.2}});
    w.walls.push_back({{x, y + 0.2}, {13.7 - 0.05 * ((i + 1) % 3), y + 0.2}});
  }
  // Furniture.
  w.furniture.push_back(furniture("lab_table", {2.5, 2.5, 0.0}, 1.6, 0.8));
  w.furniture.push_back(furniture("lab_desk", {6.0, 8.5, 0.0}, 1.4, 0.7));
  w.furniture.push_back(furniture("cabinet", {7.6, 4.2, 0.0}, 0.5, 1.2));
  w.furniture.push_back(furniture("cart", {5.5, 2.0, 0.5}, 0.8, 0.5));
  w.furniture.push_back(furniture("sofa", {12.5, 9.2, 0.0}, 2.0, 0.8));
  w.furniture.push_back(furniture("coffee_table", {12.0, 7.5, 0.3}, 1.0, 0.6));
  w.furniture.push_back(furniture("armchair", {9.2, 8.8, -0.4}, 0.8, 0.8));
  w.furniture.push_back(furniture("hall_shelf", {13.7, 2.5, 0.0}, 0.4, 2.0));
  w.furniture.push_back(furniture("printer", {9.0, 0.5, 0.0}, 0.6, 0.5));
  w.furniture.push_back(furniture("bin", {12.5, 0.4, 0.0}, 0.4, 0.4));
  for (int i = 0; i < 6; ++i)
    w.furniture.push_back(furniture("chair_" + std::to_string(i),
                                    {1.5 + i * 0.9, (i % 2) ? 3.3 : 1.7, 0.3 * i}, 0.45, 0.45));
  // Rooms.
  auto room = [&](std::string name, std::vector<Vec2> outline, Pose2 frame) {
    Room r;
    r.name = std::move(name);
    r.outline = std::move(outline);
    r.frame = frame;
    w.rooms.push_back(r);
  };
  room("lab", {{0, 0}, {8, 0}, {8, 10}, {0, 10}}, {4, 5, 0});
  room("hallway", {{8, 0}, {14, 0}, {14, 5}, {8, 5}}, {11, 2.5, 0});
  room("lounge", {{8, 5}, {14, 5}, {14, 10}, {8, 10}}, {11, 7.5, 0});
  // People.
  Person a;
  a.name = "alice";
  a.path = {{1.5, 4.5}, {6.5, 4.5}, {6.5, 6.5}, {1.5, 6.5}};
  a.speed_mps = 0.8;
  a.loop = true;
  a.pause_s = 1.0;
  w.people.push_back(a);
  Person b;
  b.name = "bob";
  b.path = {{6.5, 7.5}, {9.5, 7.55}, {10.95, 6.0}, {10.95, 3.8}};
  b.speed_mps = 1.0;
  b.pause_s = 2.0;
  w.people.push_back(b);
  Person c;
  c.name = "carol";
  c.path = {{9.0, 1.6}, {13.0, 1.6}};
  c.speed_mps = 0.6;
  c.radius_m = 0.22;
  w.people.push_back(c);
  // A rearrangement after teaching.
  Layout l;
  l.name = "rearranged";
  FurnitureMove m;
  m.furniture = "lab_table";
  m.pose = Pose2{3.0, 7.5, 0.5};
  l.moves.push_back(m);
  FurnitureMove gone;
  gone.furniture = "cart";
  gone.removed = true;
  l.moves.push_back(gone);
  l.added.push_back(furniture("crate", {10.0, 3.5, 0.0}, 0.6, 0.6));
  w.layouts.push_back(l);
  w.start = {2.0, 5.5, 0.0};
  return w;
}

// A floor of cols x rows offices (5 x 4 m each) whose walls are cut into 0.2 m pieces, as a
// floor plan traced from an occupancy image is: thousands of short segments. Every office
// has a 1 m doorway to the east and to the north; the robot starts in the first office.
inline World office_floor(int cols, int rows) {
  World w;
  w.name = "office_floor";
  const double ox = 5.0, oy = 4.0, piece = 0.2;
  auto wall = [&](Vec2 a, Vec2 b) {
    const int n = std::max(1, static_cast<int>(std::round((b - a).norm() / piece)));
    for (int i = 0; i < n; ++i) w.walls.push_back({a + (b - a) * (double(i) / n), a + (b - a) * (double(i + 1) / n)});
  };
  for (int r = 0; r <= rows; ++r)
    for (int c = 0; c < cols; ++c) {
      const double x = c * ox, y = r * oy;
      if (r == 0 || r == rows) {
        wall({x, y}, {x + ox, y});
      } else {  // doorway from 2 to 3 m along
        wall({x, y}, {x + 2.0, y});
        wall({x + 3.0, y}, {x + ox, y});
      }
    }
  for (int c = 0; c <= cols; ++c)
    for (int r = 0; r < rows; ++r) {
      const double x = c * ox, y = r * oy;
      if (c == 0 || c == cols) {
        wall({x, y}, {x, y + oy});
      } else {  // doorway from 1.5 to 2.5 m along
        wall({x, y}, {x, y + 1.5});
        wall({x, y + 2.5}, {x, y + oy});
      }
    }
  w.start = {2.5, 2.0, 0.3};
  return w;
}

}  // namespace magellan::hal::sim::test
