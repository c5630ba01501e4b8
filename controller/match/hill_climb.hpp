// The paper's matcher (paper 2.3 and 2.4): hill climbing over (dx, dy, dtheta) from an initial
// estimate on the reference metric, halving the step at a local maximum and stopping at a
// local maximum with the minimum step. Used for registration of short-term grids (+-6 in,
// +-2 deg, unknown cells never score), as the "paper" place-recognition matcher, and for the
// sub-cell refinement of the global search.
//
// Each iteration scores the six neighbours (+-x, +-y, +-theta at the current steps) inside the
// bounds and moves to the best one that is strictly better (ties: the first in that order);
// with none better, it may move sideways to an equal one a bounded number of times.
// The runner-up is the best score among the transforms the climb evaluated that lie outside
// the neighbourhood of the final one; with probes on, the six transforms at the neighbourhood's
// edge along each axis are scored too, so a ridge (a corridor) shows as a small margin.
#pragma once

#include <cstdint>
#include <vector>

#include "controller/base/fixed_vector.hpp"
#include "controller/base/option_check.hpp"
#include "controller/base/units.hpp"
#include "controller/grid/evidence_grid.hpp"
#include "controller/match/match_types.hpp"

namespace magellan::controller::match {

struct HillClimbOptions {
  double initial_step_m = base::kPaperCell_m;       // translation step at the start (a cell)
  double initial_step_rad = hal::deg_to_rad(1.0);   // rotation step at the start
  double min_step_m = base::kPaperCell_m / 8.0;     // halving stops at this translation step
  double min_step_rad = hal::deg_to_rad(0.125);     // ... and this rotation step
  // Bounds around the initial estimate: the paper's +-6 in and +-2 deg (paper 2.4).
  double max_offset_m = base::inches(6);            // |x|, |y|
  double max_rotation_rad = hal::deg_to_rad(2.0);   // |theta|
  int max_evaluations = 1000;  // hard cap on evaluations (also sizes the history)
  // A transform at least this far from the best along x or y, or this far in theta, is a
  // different solution for the runner-up.
  double distinct_offset_m = base::kPaperCell_m;
  double distinct_rotation_rad = hal::deg_to_rad(1.0);
  bool probe_runner_up = true;  // score the six neighbourhood-edge transforms at the end
  // Moves to an equal-scoring neighbour allowed per climb when none is better. Nearest-cell
  // sampling makes the score flat around lattice transforms (a small rotation moves no cell
  // centre across a boundary near the origin), and a strict climb started there never leaves;
  // 0 gives the strict climb.
  int sideways_moves = 4;
};

// Limits of every field (base::OptionCheck).
void check(const HillClimbOptions& o, const base::OptionCheck& c);

class HillClimb {
 public:
  // Reserves the evaluation history. Throws std::invalid_argument on invalid options.
  explicit HillClimb(const HillClimbOptions& options);
  HillClimb(const HillClimb&) = delete;
  HillClimb& operator=(const HillClimb&) = delete;

  // Begins a climb of `rec` against `stored` from `initial` (cells of stored, rad). The grids
  // are borrowed and must stay unchanged until the climb is done. Returns false, and stays
  // idle, when their resolutions differ.
  bool start(const grid::EvidenceGrid& rec, const grid::EvidenceGrid& stored, Metric metric,
             const CellTransform& initial);
  // Spends at most `budget` reference evaluations. The result does not depend on the slicing.
  SearchStatus step(std::int64_t budget);
  SearchStatus status() const { return status_; }
  const MatchResult& result() const { return result_; }
  std::int64_t evaluations() const { return result_.evaluations; }
  // False when the climb stopped at max_evaluations instead of converging.
  bool converged() const { return converged_; }
  const HillClimbOptions& options() const { return options_; }

 private:
  struct Visit {
    CellTransform t;
    int score;
  };
  enum class Phase : std::uint8_t { kInitial, kNeighbours, kProbes };
  bool neighbour(int n, CellTransform& out) const;
  int evaluate(const CellTransform& t);
  void finish();

  HillClimbOptions options_;
  base::FixedVector<Visit> history_;
  const grid::EvidenceGrid* rec_ = nullptr;
  const grid::EvidenceGrid* stored_ = nullptr;
  Metric metric_ = Metric::kThreeState;
  SearchStatus status_ = SearchStatus::kIdle;
  Phase phase_ = Phase::kInitial;
  // Options in cells of the stored grid.
  double step_xy_ = 0.0, step_th_ = 0.0, min_xy_ = 0.0, min_th_ = 0.0;
  double bound_xy_ = 0.0, distinct_xy_ = 0.0;
  CellTransform initial_, current_;
  int current_score_ = 0;
  int next_ = 0;     // neighbour or probe being scored
  int best_n_ = -1;  // best strictly improving neighbour so far
  int best_n_score_ = 0;
  CellTransform best_n_t_;
  int equal_n_ = -1;  // first neighbour scoring the same as the current transform
  CellTransform equal_n_t_;
  int sideways_left_ = 0;
  int skip_ = -1;  // neighbour that leads back where the climb came from
  bool converged_ = false;
  MatchResult result_;
};

}  // namespace magellan::controller::match
