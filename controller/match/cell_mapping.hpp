// The one cell lookup both the reference and the fast matcher use (paper 2.3: "rotation turns
// the centre of each cell about the grid's origin, translation shifts it"), so that the two
// agree bit for bit. Coordinates are in cell units of a grid-centred frame.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace magellan::controller::match {

// cos and sin rounded to multiples of 2^-kRotationBits (an angle error below 1e-7 rad). With
// that rounding, c u + s v + w / 2 is exact in double precision whenever u and v are
// half-integers (lattice transforms), so the same lookup can be stepped in integers
// (RotatedGridSet) and still agree bit for bit with the reference.
inline constexpr int kRotationBits = 24;

struct Rotation {
  double c = 1.0;
  double s = 0.0;
  std::int64_t ci = std::int64_t{1} << kRotationBits;  // c * 2^kRotationBits
  std::int64_t si = 0;
  Rotation() = default;
  explicit Rotation(double theta)
      : ci(std::llround(std::ldexp(std::cos(theta), kRotationBits))),
        si(std::llround(std::ldexp(std::sin(theta), kRotationBits))) {
    c = std::ldexp(static_cast<double>(ci), -kRotationBits);
    s = std::ldexp(static_cast<double>(si), -kRotationBits);
  }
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

// The stored cells [x0, x1) x [y0, y1) whose centres can fall inside a rec_width x rec_height
// recognition grid under a translation (tx, ty) (stored cells) and rotation r: every other
// stored cell reads the recognition grid as unknown. Loops that skip such cells (the
// known-only metric, overlap counts, map adaptation) need only this span, which matters when a
// room grid is much larger than the short-term grid registered on it. The two-cell margin
// covers the rounding of the rotation; a non-finite translation gives the whole grid.
struct CellSpan {
  int x0 = 0, x1 = 0, y0 = 0, y1 = 0;
};
inline CellSpan footprint(const Rotation& r, double tx, double ty, int rec_width, int rec_height,
                          int width, int height) {
  if (!std::isfinite(tx) || !std::isfinite(ty)) return {0, width, 0, height};
  const double ac = std::abs(r.c), as = std::abs(r.s);
  const double reach_u = 0.5 * (ac * rec_width + as * rec_height);
  const double reach_v = 0.5 * (as * rec_width + ac * rec_height);
  // Stored cell j has its centre at u = j + 0.5 - width / 2 - tx.
  const double cu = tx + 0.5 * width - 0.5, cv = ty + 0.5 * height - 0.5;
  auto lo = [](double a, int n) { return static_cast<int>(std::clamp(std::floor(a) - 2.0, 0.0, static_cast<double>(n))); };
  auto hi = [](double a, int n) { return static_cast<int>(std::clamp(std::ceil(a) + 3.0, 0.0, static_cast<double>(n))); };
  return {lo(cu - reach_u, width), hi(cu + reach_u, width), lo(cv - reach_v, height), hi(cv + reach_v, height)};
}

}  // namespace magellan::controller::match
