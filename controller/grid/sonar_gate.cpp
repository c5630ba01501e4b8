// Laser-gated sonar for sweeps (see sonar_gate.hpp).
#include "controller/grid/sonar_gate.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "hal/rng.hpp"
#include "hal/word_hash.hpp"

namespace magellan::controller::grid {
namespace {
constexpr float kNone = std::numeric_limits<float>::infinity();
}  // namespace

void check(const SonarGateOptions& o, const base::OptionCheck& c) {
  c.range("tolerance_m", o.tolerance_m, 0.0, 10.0);
}

SonarGate::SonarGate(const SonarGateOptions& options, int capacity) : options_(options) {
  base::validate(options_, "sonar gate option");
  if (capacity < 0) throw std::invalid_argument("sonar gate capacity must be >= 0");
  held_.resize(static_cast<std::size_t>(capacity));
  nearest_.fill(kNone);
}

void SonarGate::begin(const hal::Vec2& centre) {
  centre_ = centre;
  count_ = 0;
  nearest_.fill(kNone);
}

int SonarGate::bin_of(double bearing_rad) const {
  const int b = static_cast<int>(std::floor(hal::wrap_angle_positive(bearing_rad) / hal::kTwoPi * kBins));
  return std::clamp(b, 0, kBins - 1);
}

bool SonarGate::hold_sonar(const hal::Pose2& sensor, double range_m, int transducer) {
  if (count_ == static_cast<int>(held_.size())) return false;
  held_[static_cast<std::size_t>(count_++)] = Reading{sensor, range_m, transducer};
  return true;
}

void SonarGate::add_laser(const hal::Pose2& emitter, double range_m, bool hit) {
  if (!hit) return;
  const hal::Vec2 p = emitter.translation() + hal::unit(emitter.theta) * range_m - centre_;
  const int b = bin_of(std::atan2(p.y, p.x));
  nearest_[b] = std::min(nearest_[b], static_cast<float>(std::hypot(p.x, p.y)));
}

bool SonarGate::passes(const hal::Pose2& sensor, double range_m, double half_cone_rad) const {
  if (!options_.enabled) return true;
  // The echo's distance from the centre along the beam axis, and the cone's bins seen from
  // the centre (the transducer sits on the ring, a few centimetres out: the tolerance covers it).
  const hal::Vec2 echo = sensor.translation() + hal::unit(sensor.theta) * range_m - centre_;
  const double echo_dist = std::hypot(echo.x, echo.y);
  const int span = static_cast<int>(std::ceil(half_cone_rad / hal::kTwoPi * kBins));
  const int mid = bin_of(sensor.theta);
  float nearest = kNone;
  for (int d = -span; d <= span; ++d) nearest = std::min(nearest, nearest_[(mid + d + kBins) % kBins]);
  return !(echo_dist > nearest + options_.tolerance_m);
}

SonarGateCounts SonarGate::fuse(EvidenceGrid& grid, const SonarModel& model, std::uint16_t excluded) {
  SonarGateCounts n;
  const double half_cone = 0.5 * model.sonar().cone_rad;
  for (int i = 0; i < count_; ++i) {
    const Reading& r = held_[static_cast<std::size_t>(i)];
    if (r.transducer >= 0 && r.transducer < 16 && ((excluded >> r.transducer) & 1u)) {
      ++n.excluded;  // judged faulty during the sweep, after it was held
      continue;
    }
    // A no-echo reading (max range) only clears near cells: nothing to gate.
    const bool no_echo = r.range_m >= model.sonar().max_range_m;
    if (!no_echo && !passes(r.sensor, r.range_m, half_cone)) {
      ++n.dropped;
      continue;
    }
    n.cells += model.fuse(grid, r.sensor, r.range_m);
    ++n.fused;
  }
  count_ = 0;
  return n;
}

}  // namespace magellan::controller::grid

namespace magellan::controller::grid {

std::uint64_t SonarGate::state_hash() const {
  hal::Fnv1a h;
  h.add(centre_);
  h.add(count_);
  hal::WordHash w;
  for (int i = 0; i < count_; ++i) {
    const Reading& r = held_[static_cast<std::size_t>(i)];
    w.add(r.sensor.x), w.add(r.sensor.y), w.add(r.sensor.theta), w.add(r.range_m), w.add(r.transducer);
  }
  w.add_words(nearest_.data(), sizeof(float) * nearest_.size());  // the laser bins, two a word
  h.add(w.value());
  return h.value();
}

}  // namespace magellan::controller::grid
