// Place recognition with no heading prior (docs/recognition.md, beyond the paper, which needed
// +-5 deg): an exact branch-and-bound over every angle of a RotatedGridSet and a translation
// window, with upper bounds from the max-pooled levels of a PooledGrid (the scheme of
// Cartographer's fast correlative scan matcher, adapted to the three-state metric), then the
// paper's hill climb on the reference metric for sub-cell, sub-degree refinement.
//
// Only the angles the RotatedGridSet was built for are searched (all of them, or the window
// of a heading prior). Work is sliced: step(budget) spends at most `budget` evaluations and
// the result does not depend on how the search was sliced. Phases:
//   1. one bound per angle over the whole window (the roots), sorted by bound;
//   2. depth-first branch-and-bound for the best lattice transform, children best-first,
//      pruning nodes whose bound is <= the best score found (exact; ties keep the first found);
//   3. the same search for the runner-up: the best lattice transform outside the neighbourhood
//      of the best (heading closer than distinct_rotation_rad and, if distinct_offset_cells > 0,
//      offsets closer than that), pruning at the runner-up found so far (exact too);
//   4. refinement by HillClimb from the best lattice transform.
// margin = lattice best - runner-up, both on the lattice, so refinement never inflates it.
#pragma once

#include <algorithm>
#include <cstdint>
#include <vector>

#include "controller/base/fixed_vector.hpp"
#include "controller/base/option_check.hpp"
#include "controller/match/fast_score.hpp"
#include "controller/match/hill_climb.hpp"

namespace magellan::controller::match {

// Refinement defaults: half-cell / half-degree steps down to 1/8, within a lattice step.
HillClimbOptions default_refinement_options();

struct GlobalSearchOptions {
  // Offsets searched: the centre given to start() +- this many cells along x and y (5 cells of
  // the default grid = +-0.6 m).
  int window_cells = 5;
  // Runner-up: headings at least this far from the best are a different solution.
  double distinct_rotation_rad = hal::deg_to_rad(15.0);
  // If > 0, offsets at least this many cells from the best (either axis) are a different
  // solution too; 0 = within the window, only the heading tells solutions apart.
  int distinct_offset_cells = 0;
  bool refine = true;  // finish with the paper's hill climb on the reference metric
  HillClimbOptions refinement = default_refinement_options();
};

// Limits of every field (base::OptionCheck).
void check(const GlobalSearchOptions& o, const base::OptionCheck& c);

class GlobalSearch {
 public:
  // Scratch for `angle_count` angles (that of the RotatedGridSets it will search). Throws
  // std::invalid_argument on invalid options.
  GlobalSearch(const GlobalSearchOptions& options, int angle_count);
  GlobalSearch(const GlobalSearch&) = delete;
  GlobalSearch& operator=(const GlobalSearch&) = delete;

  // Top block size a PooledGrid needs for a window of +-window_cells: 2 w + 1.
  static int required_block(int window_cells) { return 2 * window_cells + 1; }

  struct Request {
    Metric metric = Metric::kThreeState;
    int centre_x = 0;  // window centre, cells of the stored grid
    int centre_y = 0;
    // Only transforms scoring above this matter: subtrees that cannot beat it are pruned, and
    // when nothing beats it the result is invalid with below_floor() set (multi-grid search
    // passes the second-best score of the grids searched so far).
    int floor_score = -1;
    bool best_only = false;  // stop after the best lattice transform: no runner-up, no refinement
    // > 0: a probe, not a search. Only the this many best roots are followed, each straight
    // down its best children to the first leaves, and the result is the best leaf seen: a
    // lower bound of the exact best, cheaply (implies best_only).
    int probe_roots = 0;
  };
  // Begins a search of `rec` against `stored`. Both are borrowed until done. Returns false, and
  // stays idle, when they are not ready, not compatible, rec has another angle count, or
  // stored's top block is smaller than the window.
  bool start(const RotatedGridSet& rec, const PooledGrid& stored, const Request& request);
  bool start(const RotatedGridSet& rec, const PooledGrid& stored, Metric metric) {
    return start(rec, stored, Request{metric});
  }
  SearchStatus step(std::int64_t budget);
  SearchStatus status() const { return status_; }
  const MatchResult& result() const { return result_; }
  int lattice_score() const { return best_.bound; }
  bool below_floor() const { return below_floor_; }
  // Evaluations spent since start(), also while running.
  std::int64_t evaluations_so_far() const { return spent_; }
  // Fast evaluations spent by phases 1-2 (roots and best) and by phase 3 (runner-up).
  std::int64_t best_evaluations() const { return best_evaluations_; }
  std::int64_t runner_up_evaluations() const { return fast_evaluations_ - best_evaluations_; }
  const GlobalSearchOptions& options() const { return options_; }

 private:
  struct Node {
    int k = 0;           // angle index
    int x = 0, y = 0;    // first offset of the block (cells)
    int ex = 0, ey = 0;  // one past its last offset
    int level = 0;       // pooled level whose block covers it (0: a single offset)
    int bound = 0;       // bound, or the score of a leaf
  };
  enum class Phase : std::uint8_t { kRoots, kBest, kRunnerUp, kRefine };
  int threshold() const {
    return phase_ == Phase::kBest ? std::max(best_.bound, request_.floor_score) : runner_.bound;
  }
  bool angle_near_best(int k) const;
  bool node_inside_best(const Node& n) const;
  bool leaf_distinct(const Node& n) const;
  int& leaf(const Node& n) {
    return leaves_[(static_cast<std::size_t>(n.k) * side_ + (n.x - lo_x_)) * side_ + (n.y - lo_y_)];
  }
  void begin_tree(Phase phase);
  // Scores the next child of the node being expanded; false (nothing done) when the budget is
  // spent.
  bool expand_child(std::int64_t budget, std::int64_t& used);
  void finish_expansion();
  void end_tree();
  void finish();

  GlobalSearchOptions options_;
  int angle_count_ = 0;
  int side_ = 0;  // 2 * window + 1
  int root_level_ = 0;
  std::vector<int> leaves_;  // lattice scores seen, kUnseen where not evaluated
  std::vector<Node> roots_;  // one per angle searched, sorted by bound
  base::FixedVector<Node> stack_;  // depth-first frontier (fixed capacity)
  HillClimb hill_;
  const RotatedGridSet* rec_ = nullptr;
  const PooledGrid* stored_ = nullptr;
  Request request_;
  SearchStatus status_ = SearchStatus::kIdle;
  Phase phase_ = Phase::kRoots;
  bool below_floor_ = false;
  int lo_x_ = 0, lo_y_ = 0, hi_x_ = 0, hi_y_ = 0;
  int root_count_ = 0;  // angles searched: those of rec's window
  int next_root_ = 0;
  int probed_ = 0;  // roots followed by a probe
  bool expanding_ = false;
  Node parent_;
  int child_ = 0;
  Node children_[4];
  bool child_valid_[4] = {};
  Node best_, runner_;  // lattice leaves; bound holds the score (-1: none yet)
  int near_k_ = 1;      // headings closer than this many angle steps are near the best
  std::int64_t fast_evaluations_ = 0;
  std::int64_t best_evaluations_ = 0;
  std::int64_t spent_ = 0;
  MatchResult result_;
};

}  // namespace magellan::controller::match
