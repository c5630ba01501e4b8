// Continuous localization with short-term grids (paper 2.4).
#include "controller/localization/localizer.hpp"

#include <cmath>
#include <stdexcept>

#include "hal/rng.hpp"

namespace magellan::controller::localization {

void check(const LocalizerOptions& o, const base::OptionCheck& c) {
  c.require(o.translation_gain > 0.0 && o.translation_gain <= 1.0, "translation_gain", "must be in (0, 1]");
  c.require(o.rotation_gain > 0.0 && o.rotation_gain <= 1.0, "rotation_gain", "must be in (0, 1]");
  c.require(std::abs(o.turret_scan_radps) < 10.0, "turret_scan_radps", "must be below 10 in magnitude");
  c.range("min_free_evidence", o.min_free_evidence, 0, 1 << 15);
  c.range("min_occupied_evidence", o.min_occupied_evidence, 0, 1 << 15);
  c.range("scale_gain", o.scale_gain, 0.0, 1.0);
  c.require(o.max_scale_error >= 0.0 && o.max_scale_error < 0.5, "max_scale_error", "must be in [0, 0.5)");
  c.range("recovery_after", o.recovery_after, 0, 1 << 20);
  c.require(o.maturity_m > 0.05 && o.maturity_m < 100.0, "maturity_m", "must be in (0.05, 100)");
  c.nested("registration", o.registration);
  c.nested("adaptation", o.adaptation);
}

namespace {
const LocalizerOptions& checked(const LocalizerOptions& o) {
  base::validate(o, "localizer option");
  return o;
}
}  // namespace

Localizer::Localizer(const LocalizerOptions& options, int grids,
                     const grid::EvidenceGridOptions& grid, int room_cells,
                     const hal::RobotConfig& robot)
    : options_(checked(options)),
      fuser_(options.fusion, robot),
      registration_(options.registration),
      memory_(options.adapt_map ? room_cells : 0) {
  if (grids < 1) throw std::invalid_argument("localizer needs at least one short-term grid");
  slots_.reserve(static_cast<std::size_t>(grids));
  for (int i = 0; i < grids; ++i) slots_.push_back(Slot{grid::EvidenceGrid(grid), {}, 0.0, SlotState::kFree});
}

void Localizer::reset() {
  for (Slot& s : slots_) {
    if (s.state != SlotState::kFree) ++stats_.dropped;
    s.state = SlotState::kFree;
  }
  job_slot_ = -1;
  scheduled_ = false;
}

int Localizer::live_grids() const {
  int n = 0;
  for (const Slot& s : slots_) n += s.state != SlotState::kFree;
  return n;
}

Localizer::SlotView Localizer::slot(int i) const {
  const Slot& s = slots_[static_cast<std::size_t>(i)];
  return {s.state != SlotState::kFree, s.state == SlotState::kRegistering, s.origin, s.start_distance};
}

void Localizer::threshold(grid::EvidenceGrid& g) const {
  if (options_.min_occupied_evidence == 0 && options_.min_free_evidence == 0) return;  // no-op
  const int prior = g.prior();
  for (int y = 0; y < g.height(); ++y)
    for (int x = 0; x < g.width(); ++x) {
      const int v = g.log_odds(x, y) - prior;
      if ((v > 0 && v < options_.min_occupied_evidence) || (v < 0 && -v < options_.min_free_evidence))
        g.set_log_odds(x, y, prior);
    }
}

void Localizer::fuse(const motion::OdometryState& odo, const hal::SensorFrame& frame) {
  if (!options_.enabled) return;
  const double stagger = options_.maturity_m / static_cast<double>(slots_.size());
  if (!scheduled_) {
    next_start_ = odo.distance_m;
    scheduled_ = true;
  }
  if (odo.distance_m >= next_start_) {
    for (Slot& s : slots_) {
      if (s.state != SlotState::kFree) continue;
      s.grid.clear();
      s.origin = odo.pose;
      s.start_distance = odo.distance_m;
      s.state = SlotState::kBuilding;
      ++stats_.grids_started;
      next_start_ += stagger;
      // Catch up after a long stop of the schedule (all slots busy), without a burst.
      if (next_start_ < odo.distance_m) next_start_ = odo.distance_m + stagger;
      break;
    }
  }
  for (Slot& s : slots_) {
    if (s.state != SlotState::kBuilding) continue;
    const hal::Vec2 p = s.origin.inverse().apply(odo.pose.translation());
    const grid::TurretPose tp{p.x, p.y, hal::wrap_angle(odo.turret_rad - s.origin.theta)};
    fuser_.fuse(s.grid, tp, frame);
    if (odo.distance_m - s.start_distance >= options_.maturity_m) s.state = SlotState::kMature;
  }
}

bool Localizer::step(grid::EvidenceGrid& room, std::int64_t work_budget) {
  if (job_slot_ < 0) {
    // The oldest mature grid goes first.
    for (int i = 0; i < static_cast<int>(slots_.size()); ++i) {
      const Slot& s = slots_[static_cast<std::size_t>(i)];
      if (s.state == SlotState::kMature &&
          (job_slot_ < 0 || s.start_distance < slots_[static_cast<std::size_t>(job_slot_)].start_distance))
        job_slot_ = i;
    }
    if (job_slot_ < 0) return false;
    Slot& s = slots_[static_cast<std::size_t>(job_slot_)];
    s.state = SlotState::kRegistering;
    threshold(s.grid);
    const bool recovery = options_.recovery_after > 0 && rejected_in_row_ >= options_.recovery_after;
    stats_.recoveries += recovery;
    registration_.start(s.grid, room, s.origin, recovery);
  }
  if (registration_.step(work_budget) != match::SearchStatus::kDone) return false;
  Slot& s = slots_[static_cast<std::size_t>(job_slot_)];
  const RegistrationResult& r = registration_.result();
  if (r.accepted()) {
    ++stats_.accepted;
    stats_.recovered += r.recovery;
    stats_.partial += r.status == RegistrationStatus::kPartial;
    rejected_in_row_ = 0;
    const MapAdaptationOptions& ad = options_.adaptation;
    const bool confirms = r.status == RegistrationStatus::kAccepted && !r.recovery &&
                          (r.found.translation() - r.origin.translation()).norm() <=
                              ad.max_correction_m &&
                          std::abs(hal::wrap_angle(r.found.theta - r.origin.theta)) <=
                              ad.max_correction_rad;
    if (options_.adapt_map && confirms) {
      if (memory_room_ != &room) memory_.clear(), memory_room_ = &room;  // another room
      int flips = 0;
      stats_.adapted_cells += static_cast<std::uint64_t>(
          adapt_room_grid(room, s.grid, match::from_pose(r.found, room.resolution()),
                          options_.adaptation, &memory_, s.start_distance, &flips));
      stats_.adapted_state_changes += static_cast<std::uint64_t>(flips);
    }
  } else {
    ++stats_.rejected;
    if (r.status != RegistrationStatus::kFeatureless) ++rejected_in_row_;
  }
  s.state = SlotState::kFree;  // discarded; the memory is reused by the next grid
  job_slot_ = -1;
  return true;
}

void Localizer::corrected(const hal::Pose2& correction, const hal::Pose2& pose_before) {
  for (Slot& s : slots_)
    if (s.state != SlotState::kFree) s.origin = correction * s.origin;
  const hal::Pose2 after = correction * pose_before;
  stats_.correction_sum_m += std::hypot(after.x - pose_before.x, after.y - pose_before.y);
  stats_.correction_sum_rad += std::abs(hal::wrap_angle(correction.theta));
}

hal::Pose2 Localizer::correction_for(const hal::Pose2& pose) const {
  const hal::Pose2 full = registration_.result().correction;
  if (options_.translation_gain == 1.0 && options_.rotation_gain == 1.0) return full;
  // The offset in the robot's frame, scaled, then back to a left-composed correction.
  const hal::Pose2 d = pose.inverse() * (full * pose);
  const hal::Pose2 scaled{options_.translation_gain * d.x, options_.translation_gain * d.y,
                          options_.rotation_gain * d.theta};
  return (pose * scaled) * pose.inverse();
}

std::uint64_t Localizer::state_hash() const {
  hal::Fnv1a h;
  for (const Slot& s : slots_) {
    h.add(static_cast<int>(s.state));
    if (s.state == SlotState::kFree) continue;
    h.add(s.origin.x);
    h.add(s.origin.y);
    h.add(s.origin.theta);
    h.add(s.start_distance);
    h.add(s.grid.state_hash());
  }
  h.add(job_slot_);
  h.add(rejected_in_row_);
  h.add(next_start_);
  h.add(stats_.accepted);
  h.add(stats_.rejected);
  return h.value();
}

}  // namespace magellan::controller::localization
