#include "controller/navigation/candidate_set.hpp"

namespace magellan::controller::navigation {

void check(const CandidateOptions& o, const base::OptionCheck& c) {
  c.range("max_speed_mps", o.max_speed_mps, 0.05, 2.0);
  c.range("max_curvature_per_m", o.max_curvature_per_m, 0.1, 20.0);
  c.range("spin_radps", o.spin_radps, 0.05, 5.0);
  c.range("back_speed_mps", o.back_speed_mps, 0.01, 1.0);
}

CandidateSet::CandidateSet(const CandidateOptions& options)
    : opt_(base::validate(options, "navigation option candidates")) {
  // Curvatures grow quadratically from straight on: fine steps where the robot drives most.
  constexpr int half = kCurvatures / 2;
  for (int s = 1; s <= kSpeeds; ++s)
    for (int k = -half; k <= half; ++k) {
      const double f = static_cast<double>(k) / half;
      items_[static_cast<std::size_t>(count_++)] = {CandidateKind::kArc, opt_.max_speed_mps * s / kSpeeds,
                                                    opt_.max_curvature_per_m * f * (f < 0 ? -f : f), 0.0};
    }
  items_[static_cast<std::size_t>(count_++)] = {CandidateKind::kSpin, 0.0, 0.0, opt_.spin_radps};
  items_[static_cast<std::size_t>(count_++)] = {CandidateKind::kSpin, 0.0, 0.0, -opt_.spin_radps};
  items_[static_cast<std::size_t>(count_++)] = {CandidateKind::kBack, -opt_.back_speed_mps, 0.0, 0.0};
  items_[static_cast<std::size_t>(count_++)] = {CandidateKind::kStop, 0.0, 0.0, 0.0};
}

}  // namespace magellan::controller::navigation
