#include "controller/motion/still_check.hpp"

#include <algorithm>
#include <cmath>

#include "hal/geometry.hpp"
#include "hal/rng.hpp"

namespace magellan::controller::motion {

void check(const StillCheckOptions& o, const base::OptionCheck& c) {
  c.range("tolerance_m", o.tolerance_m, 0.0, 10.0);
  c.range("tolerance_fraction", o.tolerance_fraction, 0.0, 1.0);
  c.range("align_rad", o.align_rad, 0.0, 0.2);
  c.range("min_beams", o.min_beams, 1, hal::kSonarCount + 1);
  c.range("min_agreement", o.min_agreement, 0.0, 1.0);
}

StillCheck::StillCheck(const StillCheckOptions& options, const hal::RobotConfig& robot)
    : opt_(base::validate(options, "still check option")), sonar_(robot.sonar), laser_(robot.laser) {}

void StillCheck::begin(const hal::SensorFrame& f, double turret_rad) {
  active_ = opt_.enabled;
  turret_ = turret_rad;
  const int n = std::min(sonar_.count, hal::kSonarCount);
  Snapshot& s = snapshots_[0];
  s = Snapshot{};
  std::copy_n(f.sonar_range_m.begin(), n, s.range.begin());
  s.fresh = f.sonar_fresh;
  snapshot_count_ = 1;
  laser_count_ = f.laser_count == laser_.rays ? f.laser_count : 0;
  std::copy_n(f.laser_range_m.begin(), laser_count_, laser_range_.begin());
  laser_turret_ = f.laser_turret_rad;
  last_ = 1.0;
  lowest_ = 1.0;
}

int StillCheck::agree(double a, double b, double min_range, double max_range) const {
  // Something against the transducer (a person at the robot's side) hides what is behind it:
  // such a beam tells nothing about where the base is.
  if (a <= min_range + 0.01 || b <= min_range + 0.01) return -1;
  const bool none_a = a >= max_range - 1e-3, none_b = b >= max_range - 1e-3;
  if (none_a || none_b) return none_a == none_b ? 1 : 0;
  return std::abs(a - b) <= opt_.tolerance_m + opt_.tolerance_fraction * std::max(a, b) ? 1 : 0;
}

double StillCheck::agreement(const Snapshot& now, const Snapshot& s, const hal::SensorFrame* laser) const {
  int beams = 0;
  double agreeing = 0.0;
  const int n = std::min(sonar_.count, hal::kSonarCount);
  for (int j = 0; j < n; ++j) {
    if (!((now.fresh >> j) & 1u) || !((s.fresh >> j) & 1u)) continue;
    const int a = agree(now.range[j], s.range[j], sonar_.min_range_m, sonar_.max_range_m);
    if (a < 0) continue;
    ++beams;
    agreeing += a;
  }
  // The laser looks one way, as one sonar does: one beam, agreeing by its rays' share.
  if (laser != nullptr) {
    int rays = 0, same = 0;
    for (int i = 0; i < laser_count_; ++i) {
      const int a = agree(laser->laser_range_m[i], laser_range_[i], laser_.min_range_m, laser_.max_range_m);
      if (a < 0) continue;
      ++rays;
      same += a;
    }
    if (rays > 0) {
      ++beams;
      agreeing += static_cast<double>(same) / rays;
    }
  }
  return beams < opt_.min_beams ? -1.0 : agreeing / beams;
}

StillVerdict StillCheck::compare(const hal::SensorFrame& f, double turret_rad) {
  const int n = std::min(sonar_.count, hal::kSonarCount);
  if (!active_ || n == 0 || sonar_.spacing_rad <= 0) return StillVerdict::kUnchecked;
  // Turned by k transducer spacings, sonar i looks where sonar i + k looked at the start.
  const double turned = hal::wrap_angle(turret_rad - turret_);
  const double steps = std::round(turned / sonar_.spacing_rad);
  if (std::abs(turned - steps * sonar_.spacing_rad) > opt_.align_rad) return StillVerdict::kUnchecked;
  const int k = ((static_cast<int>(steps) % n) + n) % n;
  Snapshot now;
  for (int i = 0; i < n; ++i) {
    const int j = (i + k) % n;
    now.range[j] = f.sonar_range_m[i];
    if ((f.sonar_fresh >> i) & 1u) now.fresh = static_cast<std::uint16_t>(now.fresh | (1u << j));
  }
  // The laser only at the first snapshot's own heading: its arc is narrower than a set's step.
  const bool laser = laser_count_ > 0 && f.laser_count == laser_count_ &&
                     std::abs(hal::wrap_angle(f.laser_turret_rad - laser_turret_)) <= opt_.align_rad;
  // Against each earlier snapshot; the upper median decides: one spoilt snapshot (a person
  // in front at the first set) is outvoted, and a snapshot from after a move that went
  // unnoticed cannot vouch on its own for those after it.
  std::array<double, kSnapshots> a{};
  int compared = 0;
  for (int s = 0; s < snapshot_count_; ++s) {
    const double v = agreement(now, snapshots_[s], laser && s == 0 ? &f : nullptr);
    if (v >= 0) a[static_cast<std::size_t>(compared++)] = v;
  }
  if (snapshot_count_ < kSnapshots) snapshots_[snapshot_count_++] = now;
  if (compared == 0) return StillVerdict::kUnchecked;
  const auto middle = a.begin() + compared / 2;
  std::nth_element(a.begin(), middle, a.begin() + compared);
  last_ = *middle;
  lowest_ = std::min(lowest_, last_);
  return last_ < opt_.min_agreement ? StillVerdict::kMoved : StillVerdict::kStill;
}

std::uint64_t StillCheck::state_hash() const {
  hal::Fnv1a h;
  h.add(active_);
  h.add(turret_);
  h.add(snapshot_count_);
  for (int s = 0; s < snapshot_count_; ++s) {
    for (float r : snapshots_[s].range) h.add(r);
    h.add(snapshots_[s].fresh);
  }
  h.add(laser_count_);
  for (int i = 0; i < laser_count_; ++i) h.add(laser_range_[i]);
  h.add(laser_turret_);
  h.add(last_);
  h.add(lowest_);
  return h.value();
}

}  // namespace magellan::controller::motion
