#include "controller/navigation/escape.hpp"

#include <algorithm>
#include <cmath>

#include "hal/rng.hpp"

namespace magellan::controller::navigation {

void check(const EscapeOptions& o, const base::OptionCheck& c) {
  c.range("stuck_s", o.stuck_s, 0.5, 600.0);
  c.range("min_progress_m", o.min_progress_m, 0.0, 5.0);
  c.range("escape_s", o.escape_s, 0.1, 60.0);
}

Escape::Escape(const EscapeOptions& options) : opt_(base::validate(options, "navigation option escape")) {}

void Escape::reset() {
  anchor_us_ = 0;
  until_us_ = 0;
}

bool Escape::vote(const DriveContext& ctx, const CandidateSet& cs, Votes* votes) {
  const hal::Vec2 p = ctx.pose.translation();
  if (anchor_us_ == 0 || (p - anchor_).norm() > opt_.min_progress_m) {
    anchor_ = p;
    anchor_us_ = ctx.now_us;
  }
  // A contact ahead (the arcs centred within 90 deg of the steering direction).
  bool ahead = false;
  for (int k = 0; k < ctx.bumper_segments && k < 32; ++k)
    if ((ctx.bumpers & (1u << k)) != 0 &&
        std::abs(hal::wrap_angle(2.0 * hal::kPi * k / ctx.bumper_segments)) < 0.5 * hal::kPi)
      ahead = true;
  const bool stuck = static_cast<double>(ctx.now_us - anchor_us_) * 1e-6 > opt_.stuck_s;
  if (ctx.now_us >= until_us_ && (ahead || stuck)) {
    until_us_ = ctx.now_us + static_cast<std::uint64_t>(opt_.escape_s * 1e6);
    anchor_ = p;
    anchor_us_ = ctx.now_us;
    ++escapes_;
  }
  if (ctx.now_us >= until_us_) return false;
  // Back away first, then turn towards open floor (avoid-obstacles picks the side).
  const bool backing = static_cast<double>(until_us_ - ctx.now_us) * 1e-6 > 0.5 * opt_.escape_s;
  for (int i = 0; i < cs.size(); ++i) {
    const CandidateKind k = cs[i].kind;
    double v = -1.0;
    if (k == CandidateKind::kBack) v = backing ? 1.0 : -0.5;
    if (k == CandidateKind::kSpin) v = backing ? 0.2 : 0.8;
    if (k == CandidateKind::kArc && !backing) v = cs[i].speed_mps < 0.5 * cs.options().max_speed_mps ? 0.3 : -0.5;
    (*votes)[static_cast<std::size_t>(i)] = v;
  }
  return true;
}

std::uint64_t Escape::state_hash() const {
  hal::Fnv1a h;
  h.add(anchor_);
  h.add(anchor_us_);
  h.add(until_us_);
  h.add(escapes_);
  return h.value();
}

}  // namespace magellan::controller::navigation
