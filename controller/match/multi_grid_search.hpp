// Place recognition against every stored grid (paper 2.3: "the system repeats this process for
// each of the stored grids and selects the grid with the highest match score"), with the
// global search of match/global_search.hpp per grid. Grids are searched one by one, each
// pruned against the second-best lattice score of the grids before it (and, from the start,
// against a floor from cheap probes of every grid, which also set the order: most promising
// first, and against the best so far minus the margin cap), so the best grid, and the second
// when it comes within the cap, get exact lattice scores and the others are only shown not to
// be among them. Equal scores rank by teaching order, whatever the scanning order. The winner is then
// searched again in full: its heading runner-up and the hill-climb refinement.
//
// The paper's own recognition is selectable too (start_paper): a hill climb per stored grid
// from one initial estimate, every grid scored exactly.
//
// Sliced like the searches it runs: step(budget) spends at most `budget` evaluations, and the
// result does not depend on the slicing.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "controller/base/fixed_vector.hpp"
#include "controller/match/global_search.hpp"

namespace magellan::controller::match {

// The paper's matcher for recognition: steps of 2 cells and 2 deg halved down to 1/8, within
// +-0.6 m and +-5 deg of the initial estimate (the paper needed a heading prior of +-5 deg).
HillClimbOptions paper_recognition_options();

struct MultiGridSearchOptions {
  GlobalSearchOptions search;  // start(): per grid window, runner-up neighbourhood, refinement
  HillClimbOptions paper = paper_recognition_options();  // start_paper(): the climb per grid
  int max_grids = 256;  // capacity: stored grids one recognition can take
  // How many of the best grids get exact lattice scores and transforms: the candidates an
  // ambiguous answer lists (at least the two that the place margin needs).
  int candidates = 4;
  // With more grids than candidates, each is first probed (GlobalSearch::Request::probe_roots)
  // for a lower bound of its best score. The candidates-th highest bound is a floor no grid
  // below it can be among the candidates, so scanning prunes at it from the first grid on.
  // 0 = no probes.
  int probe_roots = 8;
  // Place margins are exact up to this many cells and reported as this beyond it: once a grid
  // scores this far above the rest, they are pruned at best - cap rather than searched for
  // the exact runner-up (the ambiguity threshold is far below it).
  int place_margin_cap = 300;
};

// Limits of every field (base::OptionCheck).
void check(const MultiGridSearchOptions& o, const base::OptionCheck& c);

class MultiGridSearch {
 public:
  // Scratch for `angle_count` angles and max_grids grids. Throws std::invalid_argument on
  // invalid options.
  MultiGridSearch(const MultiGridSearchOptions& options, int angle_count);
  MultiGridSearch(const MultiGridSearch&) = delete;
  MultiGridSearch& operator=(const MultiGridSearch&) = delete;

  // Begins recognizing `rec` among `stored` (pointers copied; the grids are borrowed until
  // done). False, and idle, when there are more than max_grids grids or one of them cannot be
  // searched against rec.
  bool start(const RotatedGridSet& rec, std::span<const PooledGrid* const> stored, Metric metric);
  // The paper's matcher instead: per grid, HillClimb from `initial` (cells, rad) on the
  // reference metric. Every grid's score is exact; lattice_score(i) holds grid i's climb score.
  bool start_paper(const grid::EvidenceGrid& rec, std::span<const PooledGrid* const> stored,
                   Metric metric, const CellTransform& initial);
  SearchStatus step(std::int64_t budget);
  SearchStatus status() const { return status_; }

  int best_index() const { return top_.empty() ? -1 : top_[0]; }       // -1: no grids
  int second_index() const { return top_.size() < 2 ? -1 : top_[1]; }  // -1: one grid
  // The best grids, best first (at most `candidates`, each within place_margin_cap of the
  // best), with their exact lattice scores and transforms.
  std::span<const int> candidates() const { return top_.view(); }
  const CellTransform& lattice_transform(int i) const { return lattice_transform_[i]; }
  // The winner's full result (refined transform, runner-up heading within the winner).
  const MatchResult& best() const { return winner_; }
  // Lattice score of grid i when it is one of the two best (the second only while within the
  // margin cap of the best), else -1 or its score (it was shown not to beat them);
  // with start_paper(), the climb's score of every grid.
  int lattice_score(int i) const { return lattice_[i]; }
  // Winner's lattice score minus the second grid's, at most place_margin_cap: how clearly the
  // place was recognized.
  int place_margin() const;
  std::int64_t evaluations() const { return evaluations_; }
  // Where the search is: the grid being searched, probing or not, and the work spent on it so
  // far (for state hashes; evaluations() counts finished grids only).
  std::uint64_t progress_hash() const;

 private:
  bool begin(std::span<const PooledGrid* const> stored, bool need_blocks);
  void record(int score, const CellTransform& t);  // grid order_[next_] scored `score` at t
  bool beats(int g, int h) const;  // grid g ranks above grid h (-1: none)
  void start_next();

  MultiGridSearchOptions options_;
  GlobalSearch search_;
  HillClimb hill_;
  bool paper_ = false;
  const grid::EvidenceGrid* rec_grid_ = nullptr;
  CellTransform initial_;
  base::FixedVector<const PooledGrid*> stored_;
  base::FixedVector<int> lattice_;
  const RotatedGridSet* rec_ = nullptr;
  Metric metric_ = Metric::kThreeState;
  SearchStatus status_ = SearchStatus::kIdle;
  bool probing_ = false;  // the probes are running (grid next_)
  int probe_floor_ = -1;  // candidates-th highest probe score - 1
  base::FixedVector<int> probes_;
  base::FixedVector<int> order_;  // grids in scanning order (teaching order, or by probe once probed)
  int next_ = 0;        // grid being scanned; == size once the winner's full search runs
  bool final_ = false;  // the winner's full search is running
  base::FixedVector<int> top_;  // the best grids so far, best first
  base::FixedVector<CellTransform> lattice_transform_;
  MatchResult winner_;
  std::int64_t evaluations_ = 0;
};

}  // namespace magellan::controller::match
