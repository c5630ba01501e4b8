// Hill-climbing registration (paper 2.3 and 2.4).
#include "controller/match/hill_climb.hpp"

#include <cmath>
#include <stdexcept>

#include "controller/match/reference_score.hpp"

namespace magellan::controller::match {

void check(const HillClimbOptions& o, const base::OptionCheck& c) {
  c.require(o.initial_step_m > 0.0 && std::isfinite(o.initial_step_m), "initial_step_m", "must be positive");
  c.require(o.initial_step_rad > 0.0 && std::isfinite(o.initial_step_rad), "initial_step_rad", "must be positive");
  c.require(o.min_step_m > 0.0 && o.min_step_m <= o.initial_step_m, "min_step_m", "must be positive and at most initial_step_m");
  c.require(o.min_step_rad > 0.0 && o.min_step_rad <= o.initial_step_rad, "min_step_rad", "must be positive and at most initial_step_rad");
  c.range("max_offset_m", o.max_offset_m, 0.0, 1e3);
  c.range("max_rotation_rad", o.max_rotation_rad, 0.0, 2.0 * hal::kPi);
  c.range("max_evaluations", o.max_evaluations, 1, 1 << 24);
  c.range("sideways_moves", o.sideways_moves, 0, 1 << 20);
  c.require(o.distinct_offset_m > 0.0 && std::isfinite(o.distinct_offset_m), "distinct_offset_m", "must be positive");
  c.require(o.distinct_rotation_rad > 0.0 && std::isfinite(o.distinct_rotation_rad), "distinct_rotation_rad", "must be positive");
}

HillClimb::HillClimb(const HillClimbOptions& options) : options_(options) {
  base::validate(options_, "hill climb option");
  history_ = base::FixedVector<Visit>(static_cast<std::size_t>(options_.max_evaluations) + 7);
}

bool HillClimb::start(const grid::EvidenceGrid& rec, const grid::EvidenceGrid& stored,
                      Metric metric, const CellTransform& initial) {
  status_ = SearchStatus::kIdle;
  result_ = MatchResult{};
  history_.clear();
  if (rec.resolution() != stored.resolution()) return false;
  rec_ = &rec;
  stored_ = &stored;
  metric_ = metric;
  const double res = stored.resolution();
  step_xy_ = options_.initial_step_m / res;
  step_th_ = options_.initial_step_rad;
  min_xy_ = options_.min_step_m / res;
  min_th_ = options_.min_step_rad;
  bound_xy_ = options_.max_offset_m / res;
  distinct_xy_ = options_.distinct_offset_m / res;
  initial_ = current_ = initial;
  phase_ = Phase::kInitial;
  next_ = 0;
  best_n_ = equal_n_ = -1;
  skip_ = -1;
  sideways_left_ = options_.sideways_moves;
  converged_ = false;
  status_ = SearchStatus::kRunning;
  return true;
}

int HillClimb::evaluate(const CellTransform& t) {
  const int s = reference_score(*rec_, *stored_, t, metric_);
  ++result_.evaluations;
  ++result_.reference_evaluations;
  history_.push_back({t, s});  // refused once full: the history is advisory
  return s;
}

// Neighbour n: +x, -x, +y, -y, +theta, -theta; false when outside the bounds.
bool HillClimb::neighbour(int n, CellTransform& out) const {
  out = current_;
  const double sign = n % 2 == 0 ? 1.0 : -1.0;
  if (n < 2)
    out.x += sign * step_xy_;
  else if (n < 4)
    out.y += sign * step_xy_;
  else
    out.theta += sign * step_th_;
  constexpr double kSlack = 1e-9;  // bounds hit exactly by halved steps stay inside
  return std::abs(out.x - initial_.x) <= bound_xy_ + kSlack &&
         std::abs(out.y - initial_.y) <= bound_xy_ + kSlack &&
         std::abs(out.theta - initial_.theta) <= options_.max_rotation_rad + kSlack;
}

SearchStatus HillClimb::step(std::int64_t budget) {
  std::int64_t used = 0;
  while (status_ == SearchStatus::kRunning) {
    if (phase_ == Phase::kInitial) {
      if (used == budget) break;
      current_score_ = evaluate(current_);
      ++used;
      phase_ = Phase::kNeighbours;
      continue;
    }
    if (phase_ == Phase::kNeighbours) {
      if (next_ < 6) {
        CellTransform t;
        if (next_ == skip_ || !neighbour(next_, t)) {
          ++next_;
          continue;
        }
        if (result_.evaluations >= options_.max_evaluations) {  // cap: stop where we are
          phase_ = Phase::kProbes;
          next_ = 0;
          continue;
        }
        if (used == budget) break;
        const int s = evaluate(t);
        ++used;
        if (s > current_score_ && (best_n_ < 0 || s > best_n_score_)) {
          best_n_ = next_, best_n_score_ = s, best_n_t_ = t;
        }
        if (s == current_score_ && equal_n_ < 0) equal_n_ = next_, equal_n_t_ = t;
        ++next_;
        continue;
      }
      if (best_n_ >= 0) {  // move uphill; do not score the way back
        current_ = best_n_t_;
        current_score_ = best_n_score_;
        skip_ = best_n_ ^ 1;
      } else if (equal_n_ >= 0 && sideways_left_ > 0) {  // across a plateau
        current_ = equal_n_t_;
        skip_ = equal_n_ ^ 1;
        --sideways_left_;
      } else if (step_xy_ <= min_xy_ && step_th_ <= min_th_) {
        converged_ = true;
        phase_ = Phase::kProbes;
      } else {
        step_xy_ = std::max(0.5 * step_xy_, min_xy_);
        step_th_ = std::max(0.5 * step_th_, min_th_);
        skip_ = -1;
      }
      next_ = 0;
      best_n_ = equal_n_ = -1;
      continue;
    }
    // Probes at the neighbourhood's edge along each axis.
    if (options_.probe_runner_up && next_ < 6) {
      if (used == budget) break;
      CellTransform t = current_;
      const double sign = next_ % 2 == 0 ? 1.0 : -1.0;
      if (next_ < 2)
        t.x += sign * distinct_xy_;
      else if (next_ < 4)
        t.y += sign * distinct_xy_;
      else
        t.theta += sign * options_.distinct_rotation_rad;
      evaluate(t);
      ++used;
      ++next_;
      continue;
    }
    finish();
  }
  return status_;
}

void HillClimb::finish() {
  MatchResult& r = result_;
  r.valid = true;
  r.transform = current_;
  r.pose = to_pose(current_, stored_->resolution());
  r.score = current_score_;
  constexpr double kSlack = 1e-9;
  for (const Visit& v : history_) {
    const bool distinct =
        std::abs(v.t.x - current_.x) >= distinct_xy_ - kSlack ||
        std::abs(v.t.y - current_.y) >= distinct_xy_ - kSlack ||
        std::abs(v.t.theta - current_.theta) >= options_.distinct_rotation_rad - kSlack;
    if (distinct && (!r.has_runner_up || v.score > r.runner_up_score)) {
      r.has_runner_up = true;
      r.runner_up_score = v.score;
      r.runner_up = v.t;
    }
  }
  r.margin = r.score - r.runner_up_score;
  status_ = SearchStatus::kDone;
}

}  // namespace magellan::controller::match
