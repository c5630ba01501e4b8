// The fixed set of drive commands every reactive behaviour votes over (DAMN-style
// arbitration, paper 2.5): arcs of a few curvatures at a few speeds, turns on the spot both
// ways, backing straight, and standing still. A synchro-drive base translates along its
// steering direction and turns it at a rate, so an arc of curvature k at speed v is the
// command (v, k * v).
#pragma once

#include <array>
#include <cstdint>

#include "controller/base/option_check.hpp"

namespace magellan::controller::navigation {

inline constexpr int kCurvatures = 11;
inline constexpr int kSpeeds = 3;
inline constexpr int kMaxCandidates = kCurvatures * kSpeeds + 4;

enum class CandidateKind : std::uint8_t { kArc, kSpin, kBack, kStop };

struct DriveCandidate {
  CandidateKind kind = CandidateKind::kStop;
  double speed_mps = 0.0;        // along the steering direction (negative: backing)
  double curvature_per_m = 0.0;  // arcs
  double spin_radps = 0.0;       // turns on the spot
};

struct CandidateOptions {
  // Cruise speed of the fastest arcs; the others are 1/3 and 2/3 of it. 0.4 m/s is the
  // skeleton go-to-pose's cruise speed, under the Nomad 200's 0.6 m/s.
  double max_speed_mps = 0.4;
  // Sharpest arc (1/m): a 0.4 m radius turns the robot round a door jamb; the others are
  // spread towards straight on (see candidate_set.cpp).
  double max_curvature_per_m = 2.5;
  double spin_radps = 0.8;        // turning on the spot
  double back_speed_mps = 0.1;    // backing straight (escape)
};

void check(const CandidateOptions& o, const base::OptionCheck& c);

class CandidateSet {
 public:
  explicit CandidateSet(const CandidateOptions& options);
  int size() const { return count_; }
  const DriveCandidate& operator[](int i) const { return items_[static_cast<std::size_t>(i)]; }
  const CandidateOptions& options() const { return opt_; }

 private:
  CandidateOptions opt_;
  std::array<DriveCandidate, kMaxCandidates> items_{};
  int count_ = 0;
};

}  // namespace magellan::controller::navigation
