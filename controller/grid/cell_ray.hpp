// Grid traversal along a segment (Amanatides & Woo), shared by the narrow-beam sensor models
// (IR and laser, paper 2.2.1). Visits every cell the segment crosses exactly once, in order.
#pragma once

#include <cmath>
#include <cstdlib>

#include "controller/grid/evidence_grid.hpp"

namespace magellan::controller::grid {

// Calls visit(Cell, bool last) for each cell from the one containing `from` to the one
// containing `to` (both in the grid frame, metres); `last` marks the cell containing `to`.
// Cells outside the grid are skipped, so a segment may start or end outside it. The walk
// always ends in the cell of `to`: the step counts per axis are fixed from the end cells, so
// rounding can change the order of steps but not where the walk finishes.
template <typename Visit>
void trace_cells(const EvidenceGrid& grid, hal::Vec2 from, hal::Vec2 to, Visit&& visit) {
  const hal::Vec2 a = grid.to_cell_coordinates(from);
  const hal::Vec2 b = grid.to_cell_coordinates(to);
  if (!std::isfinite(a.x) || !std::isfinite(a.y) || !std::isfinite(b.x) || !std::isfinite(b.y))
    return;
  int cx = static_cast<int>(std::floor(a.x));
  int cy = static_cast<int>(std::floor(a.y));
  const int ex = static_cast<int>(std::floor(b.x));
  const int ey = static_cast<int>(std::floor(b.y));
  int nx = std::abs(ex - cx);
  int ny = std::abs(ey - cy);
  const int sx = ex > cx ? 1 : -1;
  const int sy = ey > cy ? 1 : -1;
  const double dx = b.x - a.x;
  const double dy = b.y - a.y;
  constexpr double kInf = 1e300;
  // Parameter t in [0, 1] along the segment at which the walk crosses the next x / y boundary.
  const double tdx = dx != 0.0 ? std::abs(1.0 / dx) : kInf;
  const double tdy = dy != 0.0 ? std::abs(1.0 / dy) : kInf;
  double tx = dx > 0.0 ? (cx + 1 - a.x) * tdx : dx < 0.0 ? (a.x - cx) * tdx : kInf;
  double ty = dy > 0.0 ? (cy + 1 - a.y) * tdy : dy < 0.0 ? (a.y - cy) * tdy : kInf;
  while (true) {
    const bool last = nx == 0 && ny == 0;
    if (grid.contains(cx, cy)) visit(Cell{cx, cy}, last);
    if (last) return;
    if (ny == 0 || (nx > 0 && tx <= ty)) {
      cx += sx;
      tx += tdx;
      --nx;
    } else {
      cy += sy;
      ty += tdy;
      --ny;
    }
  }
}

}  // namespace magellan::controller::grid
