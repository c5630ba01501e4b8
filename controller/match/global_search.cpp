// Branch-and-bound place recognition over 360 deg, then hill-climb refinement
// (docs/recognition.md; paper 2.3 for the metric and the refinement).
#include "controller/match/global_search.hpp"

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstdlib>
#include <stdexcept>

#include "controller/base/units.hpp"

namespace magellan::controller::match {
namespace {

constexpr int kUnseen = INT_MIN;

}  // namespace

HillClimbOptions default_refinement_options() {
  HillClimbOptions o;
  o.initial_step_m = 0.5 * base::kPaperCell_m;
  o.initial_step_rad = hal::deg_to_rad(0.5);
  o.min_step_m = base::kPaperCell_m / 8.0;
  o.min_step_rad = hal::deg_to_rad(0.125);
  o.max_offset_m = base::kPaperCell_m;
  o.max_rotation_rad = hal::deg_to_rad(1.0);
  o.max_evaluations = 300;
  o.probe_runner_up = false;  // the runner-up comes from the lattice search
  return o;
}

void check(const GlobalSearchOptions& o, const base::OptionCheck& c) {
  c.range("window_cells", o.window_cells, 0, 31);
  c.require(o.distinct_rotation_rad > 0.0 && std::isfinite(o.distinct_rotation_rad), "distinct_rotation_rad", "must be positive");
  c.range("distinct_offset_cells", o.distinct_offset_cells, 0, 1 << 16);
  c.nested("refinement", o.refinement);
}

GlobalSearch::GlobalSearch(const GlobalSearchOptions& options, int angle_count)
    : options_(options), angle_count_(angle_count), hill_(options.refinement) {
  base::validate(options_, "global search option");
  if (angle_count_ < 1) throw std::invalid_argument("angle_count must be >= 1");
  side_ = required_block(options_.window_cells);
  leaves_.assign(static_cast<std::size_t>(angle_count_) * side_ * side_, kUnseen);
  roots_.assign(angle_count_, Node{});
  // Depth-first: at most four siblings waiting per level, and levels halve the block (<= 7).
  stack_ = base::FixedVector<Node>(4 * 8);
  const double step = hal::kTwoPi / angle_count_;
  near_k_ = std::max(1, static_cast<int>(std::ceil(options_.distinct_rotation_rad / step - 1e-9)));
}

bool GlobalSearch::start(const RotatedGridSet& rec, const PooledGrid& stored,
                         const Request& request) {
  status_ = SearchStatus::kIdle;
  result_ = MatchResult{};
  below_floor_ = false;
  if (!compatible(rec, stored) || rec.angle_count() != angle_count_ || stored.max_block() < side_)
    return false;
  root_level_ = 0;
  while (stored.block(root_level_) < side_) ++root_level_;
  rec_ = &rec;
  stored_ = &stored;
  request_ = request;
  root_count_ = rec.window().count;
  const int w = options_.window_cells;
  lo_x_ = request.centre_x - w, hi_x_ = request.centre_x + w;
  lo_y_ = request.centre_y - w, hi_y_ = request.centre_y + w;
  std::fill(leaves_.begin(), leaves_.end(), kUnseen);
  best_ = Node{}, best_.bound = -1;
  runner_ = Node{}, runner_.bound = -1;
  fast_evaluations_ = best_evaluations_ = spent_ = 0;
  next_root_ = 0;
  probed_ = 0;
  if (request_.probe_roots > 0) request_.best_only = true;
  phase_ = Phase::kRoots;
  status_ = SearchStatus::kRunning;
  return true;
}

bool GlobalSearch::angle_near_best(int k) const {
  const int d = std::abs(k - best_.k);
  return std::min(d, angle_count_ - d) < near_k_;
}

bool GlobalSearch::node_inside_best(const Node& n) const {
  if (!angle_near_best(n.k)) return false;
  const int r = options_.distinct_offset_cells;
  if (r == 0) return true;
  return n.x > best_.x - r && n.ex - 1 < best_.x + r && n.y > best_.y - r && n.ey - 1 < best_.y + r;
}

bool GlobalSearch::leaf_distinct(const Node& n) const {
  if (!angle_near_best(n.k)) return true;
  const int r = options_.distinct_offset_cells;
  return r > 0 && (std::abs(n.x - best_.x) >= r || std::abs(n.y - best_.y) >= r);
}

void GlobalSearch::begin_tree(Phase phase) {
  phase_ = phase;
  next_root_ = 0;
  stack_.clear();
  expanding_ = false;
  if (phase != Phase::kRunnerUp) return;
  // Seed the runner-up with every lattice transform already scored outside the neighbourhood.
  Node n;
  for (int i = 0; i < root_count_; ++i) {
    n.k = rec_->window_angle(i);
    for (n.x = lo_x_; n.x <= hi_x_; ++n.x) {
      for (n.y = lo_y_; n.y <= hi_y_; ++n.y) {
        const int s = leaf(n);
        if (s != kUnseen && s > runner_.bound && leaf_distinct(n)) runner_ = n, runner_.bound = s;
      }
    }
  }
}

SearchStatus GlobalSearch::step(std::int64_t budget) {
  std::int64_t used = 0;
  while (status_ == SearchStatus::kRunning) {
    if (phase_ == Phase::kRoots) {
      if (next_root_ < root_count_) {
        if (used == budget) break;
        Node& r = roots_[next_root_];
        r = Node{rec_->window_angle(next_root_), lo_x_, lo_y_, hi_x_ + 1, hi_y_ + 1, root_level_, 0};
        r.bound = fast_score(*rec_, r.k, *stored_, r.level, r.x, r.y, request_.metric);
        ++used, ++fast_evaluations_, ++next_root_;
        continue;
      }
      std::sort(roots_.begin(), roots_.begin() + root_count_, [](const Node& a, const Node& b) {
        return a.bound != b.bound ? a.bound > b.bound : a.k < b.k;
      });
      begin_tree(Phase::kBest);
      continue;
    }
    if (phase_ == Phase::kRefine) {
      const std::int64_t before = hill_.evaluations();
      hill_.step(budget - used);
      used += hill_.evaluations() - before;
      if (hill_.status() == SearchStatus::kDone)
        finish();
      else
        break;
      continue;
    }
    // Tree phases.
    if (expanding_) {
      if (child_ == 4) {
        finish_expansion();
        continue;
      }
      if (!expand_child(budget, used)) break;
      continue;
    }
    if (!stack_.empty()) {
      const Node n = stack_.back();
      stack_.pop_back();
      if (n.bound <= threshold()) continue;
      parent_ = n, child_ = 0, expanding_ = true;
      continue;
    }
    if (next_root_ < root_count_) {
      const Node& r = roots_[next_root_++];
      if (r.bound <= threshold()) {
        next_root_ = root_count_;  // sorted: no later root can beat the threshold either
        continue;
      }
      if (phase_ == Phase::kRunnerUp && (r.level == 0 ? !leaf_distinct(r) : node_inside_best(r)))
        continue;
      if (r.level == 0) {  // a window of one offset: the root is the leaf
        Node c = r;
        if (leaf(c) == kUnseen) leaf(c) = c.bound;
        if (phase_ == Phase::kBest && c.bound > best_.bound) best_ = c;
        if (phase_ == Phase::kRunnerUp && c.bound > runner_.bound) runner_ = c;
        if (request_.probe_roots > 0 && ++probed_ == request_.probe_roots) next_root_ = root_count_;
        continue;
      }
      stack_.push_back(r);
      continue;
    }
    end_tree();
  }
  spent_ += used;
  return status_;
}

bool GlobalSearch::expand_child(std::int64_t budget, std::int64_t& used) {
  // Children split the parent's block at the block size of the level below.
  const int half = stored_->block(parent_.level - 1);
  Node c;
  c.k = parent_.k;
  c.level = parent_.level - 1;
  c.x = (child_ & 1) ? parent_.x + half : parent_.x;
  c.ex = (child_ & 1) ? parent_.ex : std::min(parent_.x + half, parent_.ex);
  c.y = (child_ >> 1) ? parent_.y + half : parent_.y;
  c.ey = (child_ >> 1) ? parent_.ey : std::min(parent_.y + half, parent_.ey);
  bool valid = c.x < c.ex && c.y < c.ey;
  if (valid && phase_ == Phase::kRunnerUp) valid = c.level == 0 ? leaf_distinct(c) : !node_inside_best(c);
  if (valid) {
    if (c.level == 0 && leaf(c) != kUnseen) {
      c.bound = leaf(c);
    } else {
      if (used == budget) return false;
      c.bound = fast_score(*rec_, c.k, *stored_, c.level, c.x, c.y, request_.metric);
      ++used, ++fast_evaluations_;
      if (c.level == 0) leaf(c) = c.bound;
    }
    if (c.level == 0) {
      if (phase_ == Phase::kBest && c.bound > best_.bound) best_ = c;
      if (phase_ == Phase::kRunnerUp && c.bound > runner_.bound) runner_ = c;
    }
  }
  children_[child_] = c;
  child_valid_[child_] = valid;
  ++child_;
  return true;
}

void GlobalSearch::finish_expansion() {
  expanding_ = false;
  if (parent_.level - 1 == 0) {  // leaves were handled as they were scored
    if (request_.probe_roots > 0) {  // a probe follows one descent per root
      stack_.clear();
      if (++probed_ == request_.probe_roots) next_root_ = root_count_;
    }
    return;
  }
  int order[4] = {0, 1, 2, 3};
  std::sort(order, order + 4, [&](int a, int b) {
    if (child_valid_[a] != child_valid_[b]) return child_valid_[a];
    return children_[a].bound != children_[b].bound ? children_[a].bound > children_[b].bound
                                                    : a < b;
  });
  // Push worst first so the best child is expanded next.
  for (int i = 3; i >= 0; --i) {
    const int c = order[i];
    if (child_valid_[c] && children_[c].bound > threshold()) stack_.push_back(children_[c]);
  }
}

void GlobalSearch::end_tree() {
  MatchResult& r = result_;
  if (phase_ == Phase::kBest) {
    best_evaluations_ = fast_evaluations_;
    if (best_.bound <= request_.floor_score) {  // nothing beats the floor: no exact answer
      below_floor_ = true;
      r.evaluations = fast_evaluations_;
      status_ = SearchStatus::kDone;
      return;
    }
    if (!request_.best_only) {
      begin_tree(Phase::kRunnerUp);
      return;
    }
  }
  r.has_runner_up = runner_.bound >= 0;
  r.runner_up_score = r.has_runner_up ? runner_.bound : 0;
  r.runner_up = {double(runner_.x), double(runner_.y), rec_->angle(runner_.k)};
  r.margin = best_.bound - r.runner_up_score;
  const CellTransform lattice{double(best_.x), double(best_.y), rec_->angle(best_.k)};
  r.transform = lattice;
  r.score = best_.bound;
  if (options_.refine && !request_.best_only &&
      hill_.start(*rec_->grid(), *stored_->grid(), request_.metric, lattice)) {
    phase_ = Phase::kRefine;
    return;
  }
  finish();
}

void GlobalSearch::finish() {
  MatchResult& r = result_;
  if (phase_ == Phase::kRefine) {
    r.transform = hill_.result().transform;
    r.score = hill_.result().score;
    r.reference_evaluations = hill_.result().reference_evaluations;
  }
  r.evaluations = fast_evaluations_ + r.reference_evaluations;
  r.pose = to_pose(r.transform, stored_->grid()->resolution());
  r.valid = true;
  status_ = SearchStatus::kDone;
}

}  // namespace magellan::controller::match
