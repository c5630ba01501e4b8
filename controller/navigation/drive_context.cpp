#include "controller/navigation/drive_context.hpp"

#include <cmath>

namespace magellan::controller::navigation {

hal::Pose2 along(const hal::Pose2& p, const DriveCandidate& c, double s, double max_speed_mps) {
  switch (c.kind) {
    case CandidateKind::kStop: return p;
    case CandidateKind::kSpin: return {p.x, p.y, hal::wrap_angle(p.theta + c.spin_radps * s / max_speed_mps)};
    case CandidateKind::kBack: return {p.x - s * std::cos(p.theta), p.y - s * std::sin(p.theta), p.theta};
    case CandidateKind::kArc: break;
  }
  const double k = c.curvature_per_m;
  if (std::abs(k) < 1e-9) return {p.x + s * std::cos(p.theta), p.y + s * std::sin(p.theta), p.theta};
  const double th = p.theta + k * s;
  return {p.x + (std::sin(th) - std::sin(p.theta)) / k, p.y - (std::cos(th) - std::cos(p.theta)) / k,
          hal::wrap_angle(th)};
}

}  // namespace magellan::controller::navigation
