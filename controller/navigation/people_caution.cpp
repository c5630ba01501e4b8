#include "controller/navigation/people_caution.hpp"

#include <algorithm>
#include <cmath>

namespace magellan::controller::navigation {

void check(const PeopleOptions& o, const base::OptionCheck& c) {
  c.range("ahead_m", o.ahead_m, 0.2, 5.0);
  c.range("half_angle_rad", o.half_angle_rad, 0.05, 3.2);
  c.range("stop_m", o.stop_m, 0.0, o.ahead_m);
  c.range("wait_s", o.wait_s, 0.0, 600.0);
  c.range("min_points", o.min_points, 1, 100);
}

PeopleCaution::PeopleCaution(const PeopleOptions& options)
    : opt_(base::validate(options, "navigation option people")) {}

double PeopleCaution::nearest_unmapped(const DriveContext& ctx) const {
  const ObstacleMemory& mem = *ctx.obstacles;
  int n = 0;
  double best = 1e9;
  for (int i = 0; i < mem.size(); ++i) {
    const hal::Vec2 d = mem[i].p - ctx.pose.translation();
    const double r = d.norm();
    if (r > ctx.radius_m + opt_.ahead_m) continue;
    if (std::abs(hal::wrap_angle(std::atan2(d.y, d.x) - ctx.pose.theta)) > opt_.half_angle_rad) continue;
    if (on_room_map(ctx.room_grid, mem[i].p)) continue;  // the room's walls and furniture
    ++n;
    best = std::min(best, r - ctx.radius_m);
  }
  return n >= opt_.min_points ? best : 1e9;
}

bool PeopleCaution::vote(const DriveContext& ctx, const CandidateSet& cs, Votes* votes) {
  if (ctx.room_grid == nullptr) return false;
  const double d = nearest_unmapped(ctx);
  if (d > opt_.ahead_m) {
    since_us_ = 0;
    return false;
  }
  if (since_us_ == 0) since_us_ = std::max<std::uint64_t>(ctx.now_us, 1);
  if (static_cast<double>(ctx.now_us - since_us_) * 1e-6 > opt_.wait_s) return false;
  const double vmax = cs.options().max_speed_mps;
  for (int i = 0; i < cs.size(); ++i) {
    const DriveCandidate& c = cs[i];
    double v = 0.0;
    if (c.kind == CandidateKind::kArc) v = d < opt_.stop_m ? -1.0 : 1.0 - 2.5 * c.speed_mps / vmax;
    if (c.kind == CandidateKind::kStop) v = d < opt_.stop_m ? 1.0 : 0.0;
    (*votes)[static_cast<std::size_t>(i)] = std::clamp(v, -1.0, 1.0);
  }
  return true;
}

}  // namespace magellan::controller::navigation
