// Registration of short-term grids (paper 2.4).
#include "controller/localization/registration.hpp"

#include <cmath>
#include <stdexcept>

#include "controller/match/cell_mapping.hpp"

namespace magellan::controller::localization {

const char* validate(const RegistrationOptions& o) {
  if (const char* e = match::validate(o.climb)) return e;
  if (o.evaluation_cost < 1) return "registration evaluation_cost must be >= 1";
  if (o.min_occupied_cells < 0 || o.min_score < 0 || o.min_occupied_agreement < 0)
    return "registration cell thresholds must be >= 0";
  if (!(o.min_agreement >= 0.0 && o.min_agreement <= 1.0))
    return "registration min_agreement must be in [0, 1]";
  if (!(o.min_occupied_fraction >= 0.0 && o.min_occupied_fraction <= 1.0))
    return "registration min_occupied_fraction must be in [0, 1]";
  if (!(o.min_margin_fraction >= 0.0 && o.min_margin_fraction <= 1.0))
    return "registration min_margin_fraction must be in [0, 1]";
  return nullptr;
}

const char* to_string(RegistrationStatus s) {
  switch (s) {
    case RegistrationStatus::kAccepted: return "accepted";
    case RegistrationStatus::kFeatureless: return "featureless";
    case RegistrationStatus::kWeak: return "weak";
    case RegistrationStatus::kAmbiguous: return "ambiguous";
    case RegistrationStatus::kFailed: return "failed";
    case RegistrationStatus::kAtBound: return "at bound";
  }
  return "?";
}

namespace {
const RegistrationOptions& checked(const RegistrationOptions& o) {
  if (const char* e = validate(o)) throw std::invalid_argument(e);
  return o;
}
}  // namespace

Registration::Registration(const RegistrationOptions& options)
    : options_(checked(options)), climb_(options.climb) {}

void Registration::start(const grid::EvidenceGrid& short_term, const grid::EvidenceGrid& room,
                         const hal::Pose2& origin) {
  result_ = RegistrationResult{};
  result_.origin = origin;
  short_term_ = &short_term;
  room_ = &room;
  status_ = match::SearchStatus::kDone;
  if (short_term.count(grid::CellState::kOccupied) < options_.min_occupied_cells) {
    result_.status = RegistrationStatus::kFeatureless;
    return;
  }
  // The initial transform is the grid origin's odometry pose in the room grid's frame.
  if (!climb_.start(short_term, room, match::Metric::kKnownOnly,
                    match::from_pose(origin, room.resolution()))) {
    result_.status = RegistrationStatus::kFailed;
    return;
  }
  status_ = match::SearchStatus::kRunning;
}

match::SearchStatus Registration::step(std::int64_t work_budget) {
  if (status_ != match::SearchStatus::kRunning) return status_;
  // One extra evaluation's worth is kept for the overlap count at the end.
  const std::int64_t evals = work_budget / options_.evaluation_cost;
  if (evals < 1) return status_;
  if (climb_.status() == match::SearchStatus::kRunning) {
    climb_.step(evals - (evals > 1 ? 1 : 0));
    if (climb_.status() != match::SearchStatus::kDone) return status_;
    if (evals == 1) return status_;  // the overlap count takes the next slice
  }
  judge();
  status_ = match::SearchStatus::kDone;
  return status_;
}

bool Registration::at_bound(const match::CellTransform& t) const {
  const match::CellTransform initial = match::from_pose(result_.origin, room_->resolution());
  const double bound_xy = options_.climb.max_offset_m / room_->resolution();
  const double eps_xy = 0.5 * options_.climb.min_step_m / room_->resolution();
  const double eps_th = 0.5 * options_.climb.min_step_rad;
  return std::abs(t.x - initial.x) >= bound_xy - eps_xy ||
         std::abs(t.y - initial.y) >= bound_xy - eps_xy ||
         std::abs(t.theta - initial.theta) >= options_.climb.max_rotation_rad - eps_th;
}

void Registration::judge() {
  const match::MatchResult& m = climb_.result();
  RegistrationResult& r = result_;
  r.evaluations = m.evaluations + 1;
  r.score = m.score;
  r.margin = m.margin;
  r.found = match::to_pose(m.transform, room_->resolution());
  r.found.theta = hal::wrap_angle(m.transform.theta);
  r.correction = r.found * r.origin.inverse();
  known_overlap(*short_term_, *room_, m.transform, &r.overlap, &r.occupied_agreement,
                &r.occupied_overlap);
  r.occupied_fraction =
      r.occupied_overlap > 0 ? static_cast<double>(r.occupied_agreement) / r.occupied_overlap : 0.0;
  r.agreement = r.overlap > 0 ? static_cast<double>(r.score) / r.overlap : 0.0;
  if (!m.valid) {
    r.status = RegistrationStatus::kFailed;
  } else if (r.score < options_.min_score || r.agreement < options_.min_agreement ||
             r.occupied_agreement < options_.min_occupied_agreement ||
             r.occupied_fraction < options_.min_occupied_fraction) {
    r.status = RegistrationStatus::kWeak;
  } else if (!m.has_runner_up || r.margin < options_.min_margin_fraction * r.score) {
    r.status = options_.accept_at_bound && r.margin < 0 && at_bound(m.transform)
                   ? RegistrationStatus::kAtBound
                   : RegistrationStatus::kAmbiguous;
  } else {
    r.status = RegistrationStatus::kAccepted;
  }
}

void known_overlap(const grid::EvidenceGrid& rec, const grid::EvidenceGrid& stored,
                   const match::CellTransform& t, int* overlap, int* occupied_agreement,
                   int* occupied_overlap) {
  const match::Rotation rot(t.theta);
  const int w = stored.width(), h = stored.height();
  int n = 0, occ = 0, rec_occ = 0;
  for (int jy = 0; jy < h; ++jy) {
    const double v = (jy + 0.5 - 0.5 * h) - t.y;
    for (int jx = 0; jx < w; ++jx) {
      const grid::CellState s = stored.state(jx, jy);
      if (s == grid::CellState::kUnknown) continue;
      const double u = (jx + 0.5 - 0.5 * w) - t.x;
      int sx = 0, sy = 0;
      if (!match::source_cell(rot, u, v, rec.width(), rec.height(), sx, sy)) continue;
      const grid::CellState r = rec.state(sx, sy);
      if (r == grid::CellState::kUnknown) continue;
      ++n;
      if (r != grid::CellState::kOccupied) continue;
      ++rec_occ;
      if (s == grid::CellState::kOccupied) ++occ;
    }
  }
  *overlap = n;
  *occupied_agreement = occ;
  *occupied_overlap = rec_occ;
}

}  // namespace magellan::controller::localization
