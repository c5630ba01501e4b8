#include "controller/navigation/move_to_place.hpp"

#include <algorithm>
#include <cmath>

namespace magellan::controller::navigation {

void check(const MoveOptions& o, const base::OptionCheck& c) {
  c.range("lookahead_m", o.lookahead_m, 0.1, 5.0);
  c.range("probe_m", o.probe_m, 0.05, 3.0);
  c.range("turn_on_spot_rad", o.turn_on_spot_rad, 0.1, 3.2);
  c.range("near_goal_m", o.near_goal_m, 0.0, 5.0);
}

MoveToPlace::MoveToPlace(const MoveOptions& options) : opt_(base::validate(options, "navigation option move")) {}

hal::Vec2 MoveToPlace::carrot(const DriveContext& ctx) const {
  const hal::Vec2 d = ctx.goal - ctx.from;
  const double len = d.norm();
  if (len < 1e-6) return ctx.goal;
  const hal::Vec2 u = d * (1.0 / len);
  const hal::Vec2 r = ctx.pose.translation() - ctx.from;
  const double t = std::clamp(r.x * u.x + r.y * u.y, 0.0, len);
  return ctx.from + u * std::min(len, t + opt_.lookahead_m);
}

void MoveToPlace::vote(const DriveContext& ctx, const CandidateSet& cs, Votes* votes) const {
  const hal::Vec2 target = carrot(ctx);
  const hal::Vec2 here = ctx.pose.translation();
  const double d0 = (target - here).norm();
  const double to_goal = (ctx.goal - here).norm();
  const double err = hal::wrap_angle(std::atan2(target.y - here.y, target.x - here.x) - ctx.pose.theta);
  const double vmax = cs.options().max_speed_mps;
  for (int i = 0; i < cs.size(); ++i) {
    const DriveCandidate& c = cs[i];
    double v = 0.0;
    switch (c.kind) {
      case CandidateKind::kArc: {
        const double s = std::min(opt_.probe_m, std::max(0.05, d0));
        const double d1 = (target - along(ctx.pose, c, s, vmax).translation()).norm();
        v = 0.8 * std::clamp((d0 - d1) / s, -1.0, 1.0);
        // Far from the goal faster is better; near it slower (odometric arrival is a halt).
        const double f = c.speed_mps / vmax;
        v += to_goal > opt_.near_goal_m ? 0.15 * f : -0.3 * f * (1.0 - to_goal / std::max(opt_.near_goal_m, 1e-6));
        if (std::abs(err) > opt_.turn_on_spot_rad) v -= 0.5;
        break;
      }
      case CandidateKind::kSpin:
        v = std::abs(err) > opt_.turn_on_spot_rad ? (c.spin_radps * err > 0 ? 0.9 : -0.5) : -0.4;
        break;
      case CandidateKind::kBack: v = -0.6; break;
      case CandidateKind::kStop: v = -0.2; break;
    }
    (*votes)[static_cast<std::size_t>(i)] = std::clamp(v, -1.0, 1.0);
  }
}

}  // namespace magellan::controller::navigation
