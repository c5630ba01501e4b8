#include "controller/navigation/arbiter.hpp"

#include <algorithm>
#include <cmath>

namespace magellan::controller::navigation {

void check(const ArbiterOptions& o, const base::OptionCheck& c) {
  c.range("avoid_weight", o.avoid_weight, 0.0, 100.0);
  c.range("move_weight", o.move_weight, 0.0, 100.0);
  c.range("centering_weight", o.centering_weight, 0.0, 100.0);
  c.range("people_weight", o.people_weight, 0.0, 100.0);
  c.range("escape_weight", o.escape_weight, 0.0, 100.0);
  c.range("slow_gap_m", o.slow_gap_m, 0.01, 5.0);
  c.range("min_factor", o.min_factor, 0.0, 1.0);
}

Arbiter::Arbiter(const ArbiterOptions& options) : opt_(base::validate(options, "navigation option arbiter")) {}

Decision Arbiter::decide(const CandidateSet& cs, const BehaviourVotes* behaviours, int count,
                         const Vetoes& vetoes, const Clearances& cl, const AvoidObstacles& avoid) const {
  Decision d;
  for (int i = 0; i < cs.size(); ++i) {
    const std::size_t k = static_cast<std::size_t>(i);
    if (vetoes[k]) continue;
    double s = 0.0;
    for (int b = 0; b < count; ++b)
      if (behaviours[b].votes != nullptr) s += behaviours[b].weight * (*behaviours[b].votes)[k];
    if (d.chosen < 0 || s > d.score) d.chosen = i, d.score = s;
  }
  if (d.chosen < 0) return d;
  const DriveCandidate& c = cs[d.chosen];
  const std::size_t k = static_cast<std::size_t>(d.chosen);
  if (c.kind == CandidateKind::kSpin) {
    d.steering_radps = c.spin_radps;
    return d;
  }
  if (c.kind == CandidateKind::kStop) return d;
  // Speed falls with clearance: within the stopping distance of the free path, and scaled
  // by the gap to the nearest obstacle along it.
  double v = std::abs(c.speed_mps);
  const double room = std::max(0.0, cl.free_m[k] - avoid.options().step_m);
  while (v > 0.02 && avoid.stop_distance(v) > room) v *= 0.8;
  const double gap = std::clamp((cl.gap_m[k] - avoid.options().safety_m) / opt_.slow_gap_m, 0.0, 1.0);
  v *= opt_.min_factor + (1.0 - opt_.min_factor) * gap;
  d.translation_mps = c.speed_mps < 0 ? -v : v;
  d.steering_radps = c.kind == CandidateKind::kArc ? c.curvature_per_m * v : 0.0;
  return d;
}

}  // namespace magellan::controller::navigation
