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

namespace {
// The k-th highest of values (k >= 1), or -1 when there are fewer.
int kth_highest(std::span<const int> values, std::size_t k) {
  int best[16];
  std::size_t n = 0;
  for (const int v : values) {
    std::size_t at = 0;
    while (at < n && best[at] >= v) ++at;
    if (at >= k) continue;
    if (n < k) ++n;
    for (std::size_t i = n - 1; i > at; --i) best[i] = best[i - 1];
    best[at] = v;
  }
  return n < k ? -1 : best[k - 1];
}
}  // namespace

void check(const MultiGridSearchOptions& o, const base::OptionCheck& c) {
  c.nested("search", o.search);
  c.nested("paper", o.paper);
  c.range("max_grids", o.max_grids, 1, 1 << 16);
  c.range("candidates", o.candidates, 2, 16);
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
  top_ = base::FixedVector<int>(static_cast<std::size_t>(options_.candidates));
  lattice_transform_ = base::FixedVector<CellTransform>(n);
}

bool MultiGridSearch::begin(std::span<const PooledGrid* const> stored, bool need_blocks) {
  status_ = SearchStatus::kIdle;
  stored_.clear();
  lattice_.clear();
  top_.clear();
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
  lattice_transform_.assign(stored.size(), CellTransform{});
  order_.resize(stored.size());
  for (std::size_t i = 0; i < order_.size(); ++i) order_[i] = static_cast<int>(i);
  probe_floor_ = -1;
  probing_ = !paper_ && options_.probe_roots > 0 && stored.size() > top_.capacity();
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
  const int best = best_index(), second = second_index();
  if (best < 0) return 0;
  if (second < 0) return stored_.size() > 1 ? options_.place_margin_cap : lattice_[best];
  return std::min(lattice_[best] - lattice_[second], options_.place_margin_cap);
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
    search_.start(*rec_, *stored_[best_index()], GlobalSearch::Request{metric_});
    return;
  }
  GlobalSearch::Request r{metric_};
  r.best_only = true;
  // Ties go to the grid taught first, so a grid before the last candidate may still take its
  // place with an equal score.
  const int g = order_[next_];
  const int last = top_.full() ? top_.back() : -1;
  const int kth = last >= 0 ? lattice_[last] - (g < last ? 1 : 0) : -1;
  const int capped = top_.empty() ? -1 : lattice_[top_[0]] - options_.place_margin_cap;
  r.floor_score = std::max({kth, probe_floor_, capped});
  search_.start(*rec_, *stored_[g], r);
}

bool MultiGridSearch::beats(int g, int h) const {
  return h < 0 || lattice_[g] > lattice_[h] || (lattice_[g] == lattice_[h] && g < h);
}

void MultiGridSearch::record(int score, const CellTransform& t) {
  const int g = order_[next_];
  lattice_[g] = score;
  lattice_transform_[g] = t;
  // Insert g among the best, keeping them sorted; the last falls off when there are too many.
  std::size_t at = 0;
  while (at < top_.size() && !beats(g, top_[at])) ++at;
  if (at == top_.capacity()) return;
  if (top_.full()) top_.pop_back();
  top_.push_back(g);
  for (std::size_t i = top_.size() - 1; i > at; --i) std::swap(top_[i], top_[i - 1]);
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
      record(hill_.result().score, hill_.result().transform);
      if (best_index() == order_[next_]) winner_ = hill_.result();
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
        // At least `candidates` grids score this much or more (their probes did), so a grid
        // that cannot reach it is not among the candidates.
        probe_floor_ = kth_highest(probes_.view(), top_.capacity()) - 1;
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
    // Grids that fell below the floor keep -1: they are not among the candidates.
    if (!search_.below_floor()) record(search_.lattice_score(), search_.result().transform);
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
  for (const int g : top_) h.add(g);
  return h.value();
}

}  // namespace magellan::controller::match
