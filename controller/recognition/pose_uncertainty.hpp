// How well a recognition pins each axis of the pose (beyond the paper): the score around the
// best transform is sampled on a 3 x 3 x 3 lattice (a cell and a degree apart) and a quadratic
// fitted to it by least squares; its curvature H says how fast the score falls away along each
// direction. Poses within `drop` cells of the best score are as good as the best (drop is the
// ambiguity margin), so the region 1/2 x^T H x <= drop is the pose's uncertainty, and
// covariance = 2 drop H^-1. Along a corridor the score barely falls: where the fitted region
// reaches beyond a few cells, the score is probed along that direction at doubling distances
// to see how far it stays within `drop`, and the answer is reported flat along it.
#pragma once

#include <array>

#include "controller/grid/evidence_grid.hpp"
#include "controller/match/match_types.hpp"
#include "hal/geometry.hpp"

namespace magellan::controller::recognition {

struct PoseUncertainty {
  bool valid = false;
  // Covariance of (x, y, theta) in the frame the caller asked for (m, m, rad; row-major).
  std::array<double, 9> covariance{};
  double major_m = 0.0;            // half-width of the uncertainty along its longest axis, m
  double major_direction_rad = 0;  // that axis' direction, same frame
  double minor_m = 0.0;            // ... and across it
  double theta_rad = 0.0;          // heading half-width
  bool flat = false;               // the longest axis is flat (a corridor): major_m is a probe's
  int evaluations = 0;
};

struct PoseUncertaintyOptions {
  bool enabled = true;
  // The score drop that counts as a tie, as a share of the cells the recognition grid
  // disagrees with the place on at the best transform (at least the ambiguity margin): a
  // sweep that matches its place worse has more noise to shift the best by. Calibrated on
  // the corridor and rack test worlds for 95 % coverage along the least certain axis
  // (docs/recognition.md).
  double noise_fraction = 0.35;
  // Along the least certain axis the score is probed at whole cells (the plateau of a
  // corridor is not a quadratic); beyond this half-width (cells) the answer is flat.
  double probe_beyond_cells = 3.0;
  // Probing stops at this distance (cells); a score still within drop there is flat to here.
  int max_probe_cells = 32;
};

// The uncertainty of `best` (rec against stored, reference three-state metric), with `drop`
// the smallest score difference that counts as a tie, rotated into a frame turned by
// frame_rad from the stored grid's (the place's heading in its room).
PoseUncertainty pose_uncertainty(const grid::EvidenceGrid& rec, const grid::EvidenceGrid& stored,
                                 const match::CellTransform& best, int drop, double frame_rad,
                                 const PoseUncertaintyOptions& options = {});

}  // namespace magellan::controller::recognition
