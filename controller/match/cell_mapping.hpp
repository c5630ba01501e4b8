// The one cell lookup both the reference and the fast matcher use (paper 2.3: "rotation turns
// the centre of each cell about the grid's origin, translation shifts it"), so that the two
// agree bit for bit. Coordinates are in cell units of a grid-centred frame.
#pragma once

#include <cmath>

namespace magellan::controller::match {

struct Rotation {
  double c = 1.0;
  double s = 0.0;
  Rotation() = default;
  explicit Rotation(double theta) : c(std::cos(theta)), s(std::sin(theta)) {}
};

// The recognition-grid cell containing R^-1 (u, v) for a width x height grid, or false when
// that point is outside the grid. (u, v) is a position relative to the grid centre in cells.
inline bool source_cell(const Rotation& r, double u, double v, int width, int height, int& cx,
                        int& cy) {
  const double x = std::floor(r.c * u + r.s * v + 0.5 * width);
  const double y = std::floor(r.c * v - r.s * u + 0.5 * height);
  if (!(x >= 0.0 && y >= 0.0 && x < width && y < height)) return false;
  cx = static_cast<int>(x);
  cy = static_cast<int>(y);
  return true;
}

}  // namespace magellan::controller::match
