#include "controller/navigation/avoid_obstacles.hpp"

#include <algorithm>
#include <cmath>

namespace magellan::controller::navigation {

void check(const AvoidOptions& o, const base::OptionCheck& c) {
  c.range("horizon_m", o.horizon_m, 0.2, 5.0);
  c.range("step_m", o.step_m, 0.01, 0.5);
  c.range("safety_m", o.safety_m, 0.0, 0.5);
  c.range("comfort_m", o.comfort_m, o.safety_m + 0.01, 3.0);
  c.range("decel_mps2", o.decel_mps2, 0.05, 5.0);
  c.range("reaction_s", o.reaction_s, 0.0, 2.0);
}

AvoidObstacles::AvoidObstacles(const AvoidOptions& options)
    : opt_(base::validate(options, "navigation option avoid")) {}

double AvoidObstacles::stop_distance(double v) const {
  v = std::abs(v);
  return v * v / (2.0 * opt_.decel_mps2) + v * opt_.reaction_s;
}

void AvoidObstacles::vote(const DriveContext& ctx, const CandidateSet& cs, Votes* votes, Vetoes* vetoes,
                          Clearances* cl) const {
  const ObstacleMemory& mem = *ctx.obstacles;
  const double vmax = cs.options().max_speed_mps;
  const double here = mem.nearest(ctx.pose.translation()) - ctx.radius_m;
  for (int i = 0; i < cs.size(); ++i) {
    const DriveCandidate& c = cs[i];
    double free = opt_.horizon_m, gap = here;
    if (c.kind == CandidateKind::kArc || c.kind == CandidateKind::kBack) {
      const double horizon = c.kind == CandidateKind::kBack ? 0.4 : opt_.horizon_m;
      free = horizon;
      // True where the path stops; the gap is kept otherwise. A path starting next to
      // something may move away from it: only getting closer counts.
      const auto stops_at = [&](double s) {
        const double g = mem.nearest(along(ctx.pose, c, s, vmax).translation()) - ctx.radius_m;
        if (g < opt_.safety_m && g < here + 1e-3) {
          free = std::max(0.0, s - opt_.step_m);
          return true;
        }
        gap = std::min(gap, g);
        return false;
      };
      // Every step, and within the first at a fifth and at half of it: next to something, the
      // body's closest approach to a point beside it comes in the first centimetres.
      bool stopped = stops_at(0.2 * opt_.step_m) || stops_at(0.5 * opt_.step_m);
      for (double s = opt_.step_m; !stopped && s <= horizon + 1e-9; s += opt_.step_m) stopped = stops_at(s);
    }
    const std::size_t k = static_cast<std::size_t>(i);
    cl->free_m[k] = free;
    cl->gap_m[k] = gap;
    const bool moves = c.kind == CandidateKind::kArc || c.kind == CandidateKind::kBack;
    (*vetoes)[k] = moves && free < stop_distance(c.speed_mps) + opt_.step_m;
    const double room = std::clamp((gap - opt_.safety_m) / (opt_.comfort_m - opt_.safety_m), 0.0, 1.0);
    (*votes)[k] = moves ? std::clamp(free / opt_.horizon_m, 0.0, 1.0) + room - 1.0 : 0.0;
  }
}

}  // namespace magellan::controller::navigation
