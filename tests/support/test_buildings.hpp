// A building generated in code, for the simulator tests and benchmark: a floor plan of
// cols x rows offices in thousands of short segments, as many as the caller asks for (a
// world file would have to list every one). Fixed buildings are world files under
// tests/data/worlds/ (test::fixture_world("three_rooms")).
#pragma once

#include <algorithm>
#include <cmath>

#include "tests/support/test_worlds.hpp"

namespace magellan::hal::sim::test {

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
