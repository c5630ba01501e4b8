#include "controller/navigation/doorway_centering.hpp"

#include <algorithm>
#include <cmath>

namespace magellan::controller::navigation {

void check(const CenteringOptions& o, const base::OptionCheck& c) {
  c.range("narrow_m", o.narrow_m, 0.5, 5.0);
  c.range("ahead_m", o.ahead_m, 0.1, 5.0);
  c.range("aim_m", o.aim_m, 0.1, 5.0);
}

DoorwayCentering::DoorwayCentering(const CenteringOptions& options)
    : opt_(base::validate(options, "navigation option centering")) {}

bool DoorwayCentering::vote(const DriveContext& ctx, const CandidateSet& cs, Votes* votes) const {
  const ObstacleMemory& mem = *ctx.obstacles;
  double left = opt_.narrow_m, right = opt_.narrow_m;
  const double c = std::cos(ctx.pose.theta), s = std::sin(ctx.pose.theta);
  for (int i = 0; i < mem.size(); ++i) {
    const hal::Vec2 d = mem[i].p - ctx.pose.translation();
    const double x = c * d.x + s * d.y, y = -s * d.x + c * d.y;  // robot frame
    if (x < 0.0 || x > opt_.ahead_m || std::abs(y) > opt_.narrow_m) continue;
    if (y > 0) left = std::min(left, y);
    else right = std::min(right, -y);
  }
  // A gap the body does not fit through is not a doorway but something in the way -- a
  // person straight ahead has points either side of the heading -- and aiming at its middle
  // would aim at them: that is for avoid-obstacles and the caution near people.
  if (left + right >= opt_.narrow_m || left + right < 2.0 * ctx.radius_m) return false;
  // Pure pursuit to the middle of the gap aim_m ahead.
  const double offset = 0.5 * (left - right);
  const double want = 2.0 * offset / (opt_.aim_m * opt_.aim_m);
  const double span = 2.0 * cs.options().max_curvature_per_m;
  for (int i = 0; i < cs.size(); ++i) {
    const DriveCandidate& k = cs[i];
    double v = -0.5;
    if (k.kind == CandidateKind::kArc) v = 1.0 - 4.0 * std::abs(k.curvature_per_m - want) / span;
    (*votes)[static_cast<std::size_t>(i)] = std::clamp(v, -1.0, 1.0);
  }
  return true;
}

}  // namespace magellan::controller::navigation
