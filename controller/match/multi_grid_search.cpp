// Recognition over all stored grids (paper 2.3), exact for the two best grids.
#include "controller/match/multi_grid_search.hpp"

#include <algorithm>
#include <stdexcept>

#include "controller/base/units.hpp"
#include "hal/rng.hpp"

namespace magellan::controller::match {

HillClimbOptions paper_recognition_options() {
  HillClimbOptions o;
  o.initial_step_m = 2.0 * base::kPaperCell_m;
  o.initial_step_rad = hal::deg_to_rad(2.0);
  o.max_offset_m = 0.6;
  o.max_rotation_rad = hal::deg_to_rad(5.0);
  o.distinct_offset_m = 2.0 * base::kPaperCell_m;
  o.distinct_rotation_rad = hal::deg_to_rad(2.0);
  return o;
}

void check(const MultiGridSearchOptions& o, const base::OptionCheck& c) {
  c.nested("search", o.search);
  c.nested("paper", o.paper);
  c.range("max_grids", o.max_grids, 1, 1 << 16);
  c.range("probe_roots", o.probe_roots, 0, 1 << 16);
  c.range("place_margin_cap", o.place_margin_cap, 1, 1 << 24);
}

MultiGridSearch::MultiGridSearch(const MultiGridSearchOptions& options, int angle_count)
    : options_(base::validate(options, "multi-grid search option")),
      search_(options.search, angle_count),
      hill_(options.paper) {
  const auto n = static_cast<std::size_t>(options_.max_grids);
  stored_ = base::FixedVector<const PooledGrid*>(n);
  lattice_ = base::FixedVector<int>(n);
  probes_ = base::FixedVector<int>(n);
  order_ = base::FixedVector<int>(n);
}

bool MultiGridSearch::begin(std::span<const PooledGrid* const> stored, bool need_blocks) {
  status_ = SearchStatus::kIdle;
  stored_.clear();
  lattice_.clear();
  best_ = second_ = -1;
  winner_ = MatchResult{};
  evaluations_ = 0;
  next_ = 0;
  final_ = false;
  if (stored.size() > static_cast<std::size_t>(options_.max_grids)) return false;
  const int block = GlobalSearch::required_block(options_.search.window_cells);
  for (const PooledGrid* g : stored) {
    if (g == nullptr || !g->ready()) return false;
    if (need_blocks && (!compatible(*rec_, *g) || g->max_block() < block)) return false;
  }
  stored_.assign(stored.begin(), stored.end());
  lattice_.assign(stored.size(), -1);
  probes_.assign(stored.size(), -1);
  order_.resize(stored.size());
  for (std::size_t i = 0; i < order_.size(); ++i) order_[i] = static_cast<int>(i);
  probe_floor_ = -1;
  probing_ = !paper_ && options_.probe_roots > 0 && stored.size() >= 3;
  status_ = stored_.empty() ? SearchStatus::kDone : SearchStatus::kRunning;
  if (!stored_.empty()) start_next();
  return true;
}

bool MultiGridSearch::start(const RotatedGridSet& rec, std::span<const PooledGrid* const> stored,
                            Metric metric) {
  rec_ = &rec;
  metric_ = metric;
  paper_ = false;
  return begin(stored, true);
}

bool MultiGridSearch::start_paper(const grid::EvidenceGrid& rec,
                                  std::span<const PooledGrid* const> stored, Metric metric,
                                  const CellTransform& initial) {
  rec_grid_ = &rec;
  metric_ = metric;
  initial_ = initial;
  paper_ = true;
  for (const PooledGrid* g : stored)
    if (g != nullptr && g->ready() && g->grid()->resolution() != rec.resolution()) return false;
  return begin(stored, false);
}

int MultiGridSearch::place_margin() const {
  if (best_ < 0) return 0;
  if (second_ < 0) return stored_.size() > 1 ? options_.place_margin_cap : lattice_[best_];
  return std::min(lattice_[best_] - lattice_[second_], options_.place_margin_cap);
}

// Begins the search of grid next_ (or the winner's full search once every grid is done).
void MultiGridSearch::start_next() {
  if (paper_) {
    hill_.start(*rec_grid_, *stored_[next_]->grid(), metric_, initial_);
    return;
  }
  if (probing_) {
    GlobalSearch::Request r{metric_};
    r.probe_roots = options_.probe_roots;
    search_.start(*rec_, *stored_[next_], r);
    return;
  }
  if (next_ == static_cast<int>(stored_.size())) {
    final_ = true;
    search_.start(*rec_, *stored_[best_], GlobalSearch::Request{metric_});
    return;
  }
  GlobalSearch::Request r{metric_};
  r.best_only = true;
  // Ties go to the grid taught first, so a grid before the second best may still take its
  // place with an equal score.
  const int g = order_[next_];
  const int second = second_ >= 0 ? lattice_[second_] - (g < second_ ? 1 : 0) : -1;
  const int capped = best_ >= 0 ? lattice_[best_] - options_.place_margin_cap : -1;
  r.floor_score = std::max({second, probe_floor_, capped});
  search_.start(*rec_, *stored_[g], r);
}

bool MultiGridSearch::beats(int g, int h) const {
  return h < 0 || lattice_[g] > lattice_[h] || (lattice_[g] == lattice_[h] && g < h);
}

void MultiGridSearch::record(int score) {
  const int g = order_[next_];
  lattice_[g] = score;
  if (beats(g, best_)) {
    second_ = best_, best_ = g;
  } else if (beats(g, second_)) {
    second_ = g;
  }
}

SearchStatus MultiGridSearch::step(std::int64_t budget) {
  std::int64_t used = 0;
  while (status_ == SearchStatus::kRunning) {
    if (paper_) {
      const std::int64_t before = hill_.evaluations();
      const SearchStatus s = hill_.step(budget - used);
      used += hill_.evaluations() - before;
      if (s != SearchStatus::kDone) break;
      evaluations_ += hill_.evaluations();
      record(hill_.result().score);
      if (best_ == order_[next_]) winner_ = hill_.result();
      if (++next_ == static_cast<int>(stored_.size()))
        status_ = SearchStatus::kDone;
      else
        start_next();
      continue;
    }
    const std::int64_t before = search_.evaluations_so_far();
    const SearchStatus s = search_.step(budget - used);
    used += search_.evaluations_so_far() - before;
    if (s != SearchStatus::kDone) break;
    evaluations_ += search_.result().evaluations;
    if (probing_) {
      probes_[next_] = search_.lattice_score();
      if (++next_ == static_cast<int>(stored_.size())) {
        // At least two grids score this much or more (their probes did), so a grid that
        // cannot reach it is not among the two best.
        int top = -1, second = -1;
        for (const int p : probes_) {
          if (p > top) second = top, top = p;
          else if (p > second) second = p;
        }
        probe_floor_ = second - 1;
        probing_ = false;
        next_ = 0;
        // Highest probe first: the two best grids are likely scanned first, and their exact
        // scores prune the others soonest.
        // (std::sort with the index as tie-break: stable_sort may allocate a buffer.)
        std::sort(order_.begin(), order_.end(), [&](int a, int b) {
          return probes_[a] != probes_[b] ? probes_[a] > probes_[b] : a < b;
        });
      }
      start_next();
      continue;
    }
    if (final_) {
      winner_ = search_.result();
      status_ = SearchStatus::kDone;
      break;
    }
    // Grids that fell below the floor keep -1: they are not among the two best.
    if (!search_.below_floor()) record(search_.lattice_score());
    ++next_;
    start_next();
  }
  return status_;
}

std::uint64_t MultiGridSearch::progress_hash() const {
  hal::Fnv1a h;
  h.add(status_);
  h.add(probing_);
  h.add(next_);
  h.add(final_);
  h.add(evaluations_);
  h.add(paper_ ? hill_.evaluations() : search_.evaluations_so_far());
  h.add(best_);
  h.add(second_);
  return h.value();
}

}  // namespace magellan::controller::match
