// Common vocabulary of grid matching (paper 2.3 and 2.4; docs/recognition.md).
//
// Transform convention. A transform T = (x, y, theta) maps the frame of the recognition (or
// short-term) grid into the frame of the stored grid: a point p of the recognition frame is at
// R(theta) p + t in the stored frame. When the recognition grid is centred on the robot, T is
// the robot's pose in the stored grid's frame. Searches work in cell units (x, y in cells of
// the stored grid, theta in radians); to_pose() / from_pose() convert to metres.
//
// Score domain. score(T) = sum over the cells j of the STORED grid of
//   s(rec[cell containing R(theta)^-1 (c_j - t)], stored[j]),
// where c_j is the centre of stored cell j in cell units of the grid-centred frame, and the
// containing cell is found by flooring (match/cell_mapping.hpp). Positions outside the
// recognition grid read as unknown. Both grids must share the resolution. Pulling every stored
// cell from the recognition grid (rather than pushing recognition cells) makes the score a sum
// of exactly one term per stored cell, and makes integer-cell translations commute exactly
// with rotations precomputed on the recognition grid, so the fast matcher can equal the
// reference bit for bit.
#pragma once

#include <cstdint>

#include "hal/geometry.hpp"

namespace magellan::controller::match {

enum class Metric : std::uint8_t {
  // Place recognition (paper 2.3): 1 when both cells are above the prior, both below, or both
  // exactly at it.
  kThreeState = 0,
  // Continuous localization (paper 2.4): unknown cells never score; only both-occupied and
  // both-free count.
  kKnownOnly = 1,
};

struct CellTransform {
  double x = 0.0;      // translation, stored-grid cells
  double y = 0.0;      // translation, stored-grid cells
  double theta = 0.0;  // rotation, rad
  constexpr bool operator==(const CellTransform&) const = default;
};

inline hal::Pose2 to_pose(const CellTransform& t, double resolution_m) {
  return {t.x * resolution_m, t.y * resolution_m, hal::wrap_angle(t.theta)};
}
inline CellTransform from_pose(const hal::Pose2& p, double resolution_m) {
  return {p.x / resolution_m, p.y / resolution_m, p.theta};
}

enum class SearchStatus : std::uint8_t {
  kIdle = 0,     // not started, or started with inputs it cannot use (see the searcher)
  kRunning = 1,  // more work to do: call step() again
  kDone = 2,     // result() is final
};

// What every matcher returns, so callers can say "not localized" or "ambiguous" instead of
// guessing.
struct MatchResult {
  bool valid = false;       // false until a search finished on usable inputs
  CellTransform transform;  // best transform found (cells, rad)
  hal::Pose2 pose;          // the same in metres, theta wrapped to [-pi, pi)
  int score = 0;            // score of `transform`
  // Best score of a transform that is a different solution (outside the searcher's
  // neighbourhood of the best); 0 when the search saw none.
  int runner_up_score = 0;
  CellTransform runner_up;  // where the runner-up is
  bool has_runner_up = false;
  int margin = 0;                // best minus runner-up, on the same lattice (see searchers)
  std::int64_t evaluations = 0;  // score / bound evaluations spent (all kinds)
  std::int64_t reference_evaluations = 0;  // of which per-cell reference evaluations
};

}  // namespace magellan::controller::match
