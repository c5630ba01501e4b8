// Registration of short-term grids (paper 2.4).
#include "controller/localization/registration.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "controller/match/cell_mapping.hpp"
#include "controller/match/reference_score.hpp"

namespace magellan::controller::localization {

void check(const RegistrationOptions& o, const base::OptionCheck& c) {
  c.nested("climb", o.climb);
  c.nested("recovery_climb", o.recovery_climb);
  c.range("centre_steps", o.centre_steps, 0, 64);
  c.range("evaluation_cost", o.evaluation_cost, std::int64_t{1}, std::int64_t{1} << 30);
  c.range("profile_cells", o.profile_cells, 0, 8);
  c.require(o.flat_fraction >= 0.0 && o.flat_fraction < 1.0, "flat_fraction", "must be in [0, 1)");
  c.require(o.turned_step_rad > 0.0 && o.turned_step_rad < 0.2, "turned_step_rad", "must be in (0, 0.2)");
  c.range("min_occupied_cells", o.min_occupied_cells, 0, 1 << 24);
  c.range("min_score", o.min_score, 0, 1 << 24);
  c.range("min_occupied_agreement", o.min_occupied_agreement, 0, 1 << 24);
  c.range("min_agreement", o.min_agreement, 0.0, 1.0);
  c.range("min_occupied_fraction", o.min_occupied_fraction, 0.0, 1.0);
  c.range("min_margin_fraction", o.min_margin_fraction, 0.0, 1.0);
}

const char* to_string(RegistrationStatus s) {
  switch (s) {
    case RegistrationStatus::kAccepted: return "accepted";
    case RegistrationStatus::kFeatureless: return "featureless";
    case RegistrationStatus::kWeak: return "weak";
    case RegistrationStatus::kAmbiguous: return "ambiguous";
    case RegistrationStatus::kFailed: return "failed";
    case RegistrationStatus::kAtBound: return "at bound";
    case RegistrationStatus::kPartial: return "partial";
  }
  return "?";
}

namespace {
const RegistrationOptions& checked(const RegistrationOptions& o) {
  base::validate(o, "registration option");
  return o;
}
}  // namespace

Registration::Registration(const RegistrationOptions& options)
    : options_(checked(options)), climb_(options.climb), wide_(options.recovery_climb) {}

void Registration::start(const grid::EvidenceGrid& short_term, const grid::EvidenceGrid& room,
                         const hal::Pose2& origin, bool recovery) {
  result_ = RegistrationResult{};
  result_.origin = origin;
  result_.recovery = recovery;
  short_term_ = &short_term;
  room_ = &room;
  status_ = match::SearchStatus::kDone;
  if (short_term.count(grid::CellState::kOccupied) < options_.min_occupied_cells) {
    result_.status = RegistrationStatus::kFeatureless;
    return;
  }
  // The initial transform is the grid origin's odometry pose in the room grid's frame.
  if (!climb().start(short_term, room, match::Metric::kKnownOnly,
                    match::from_pose(origin, room.resolution()))) {
    result_.status = RegistrationStatus::kFailed;
    return;
  }
  status_ = match::SearchStatus::kRunning;
}

match::SearchStatus Registration::step(std::int64_t work_budget) {
  if (status_ != match::SearchStatus::kRunning) return status_;
  // Every score evaluation, and the overlap count at the end, costs one evaluation's worth.
  std::int64_t left = work_budget / options_.evaluation_cost;
  if (left < 1) return status_;
  if (climb().status() == match::SearchStatus::kRunning) {
    const std::int64_t before = climb().result().evaluations;
    climb().step(left);
    left -= climb().result().evaluations - before;
    if (climb().status() != match::SearchStatus::kDone) return status_;
    begin_centring();
  }
  for (; centring_ && left > 0; --left) {
    centre_step();
    if (!centring_) begin_profile();
  }
  for (; profiling_ && left > 0; --left) profile_step();
  if (centring_ || profiling_ || left < 1) return status_;
  judge();
  status_ = match::SearchStatus::kDone;
  return status_;
}

void Registration::begin_centring() {
  const match::MatchResult& m = climb().result();
  best_t_ = centre_ = m.transform;
  best_score_ = m.score;
  centre_evaluations_ = 0;
  axis_ = 0;
  dir_ = 1;
  k_ = lo_ = hi_ = 0;
  centring_ = m.valid && options_.centre_steps > 0;
  profiling_ = false;
  if (!centring_) begin_profile();
}

void Registration::begin_profile() {
  const double bound = climb_options().max_offset_m / room_->resolution();
  half_ = options_.profile_cells == 0 ? 0 : std::max(options_.profile_cells, static_cast<int>(std::ceil(bound)));
  sample_ = 0;
  far_x_ = far_y_ = near_x_ = near_y_ = turned_ = std::numeric_limits<int>::min();
  profiling_ = climb().result().valid && half_ > 0;
}

void Registration::profile_step() {
  const int side = 2 * half_ + 1;
  const int slides = side * side;
  if (sample_ == slides / 2) ++sample_;  // the centre is the best itself
  match::CellTransform t = best_t_;
  int s = 0;
  if (sample_ < slides) {
    const int i = sample_ % side - half_, j = sample_ / side - half_;
    t.x += i;
    t.y += j;
    s = match::reference_score(*short_term_, *room_, t, match::Metric::kKnownOnly);
    if (std::abs(i) >= 2) far_x_ = std::max(far_x_, s);
    if (std::abs(j) >= 2) far_y_ = std::max(far_y_, s);
    if (i != 0) near_x_ = std::max(near_x_, s);
    if (j != 0) near_y_ = std::max(near_y_, s);
  } else {
    // Turned by +-1 and +-2 turned_step_rad, within a cell of the best.
    const int k = sample_ - slides;
    const int turn = k / 9 < 2 ? k / 9 - 2 : k / 9 - 1;  // -2, -1, 1, 2
    t.x += k % 3 - 1;
    t.y += k % 9 / 3 - 1;
    t.theta += turn * options_.turned_step_rad;
    s = match::reference_score(*short_term_, *room_, t, match::Metric::kKnownOnly);
    turned_ = std::max(turned_, s);
  }
  ++centre_evaluations_;
  if (++sample_ >= slides + (options_.turned_profile ? kTurnedSamples : 0)) profiling_ = false;
}

match::CellTransform Registration::along(int axis, double steps) const {
  const match::HillClimbOptions& c = climb_options();
  match::CellTransform t = centre_;
  if (axis == 0) t.x += steps * c.min_step_m / room_->resolution();
  else if (axis == 1) t.y += steps * c.min_step_m / room_->resolution();
  else t.theta += steps * c.min_step_rad;
  return t;
}

void Registration::centre_step() {
  // Walks from the climb's answer along one axis at a time, in the finest steps, while the
  // score stays at the best, and moves to the middle of that plateau (a higher score on the
  // way becomes the new best and the plateau starts there).
  ++k_;
  const match::CellTransform t = along(axis_, dir_ * k_);
  // The walk stays inside the search bounds.
  const int s = inside(t) ? match::reference_score(*short_term_, *room_, t, match::Metric::kKnownOnly)
                          : std::numeric_limits<int>::min();
  ++centre_evaluations_;
  bool go_on = k_ < options_.centre_steps;
  if (s == std::numeric_limits<int>::min()) {
    go_on = false;
  } else if (s > best_score_) {
    best_score_ = s;
    lo_ = hi_ = dir_ * k_;
  } else if (s == best_score_) {
    (dir_ > 0 ? hi_ : lo_) = dir_ * k_;
  } else {
    go_on = false;
  }
  if (go_on) return;
  k_ = 0;
  if (dir_ > 0) {
    dir_ = -1;
    return;
  }
  centre_ = along(axis_, 0.5 * (lo_ + hi_));
  dir_ = 1;
  lo_ = hi_ = 0;
  if (++axis_ == 3) {
    best_t_ = centre_;
    centring_ = false;
  }
}

match::CellTransform Registration::offset(const match::CellTransform& t) const {
  const match::CellTransform initial = match::from_pose(result_.origin, room_->resolution());
  return {std::abs(t.x - initial.x), std::abs(t.y - initial.y), std::abs(t.theta - initial.theta)};
}

bool Registration::inside(const match::CellTransform& t) const {
  const match::CellTransform d = offset(t);
  const match::HillClimbOptions& c = climb_options();
  constexpr double kSlack = 1e-9;
  const double bound_xy = c.max_offset_m / room_->resolution() + kSlack;
  return d.x <= bound_xy && d.y <= bound_xy && d.theta <= c.max_rotation_rad + kSlack;
}

bool Registration::at_bound(const match::CellTransform& t) const {
  const match::CellTransform d = offset(t);
  const match::HillClimbOptions& c = climb_options();
  // Within half the finest step of the bound.
  const double near_xy = (c.max_offset_m - 0.5 * c.min_step_m) / room_->resolution();
  return d.x >= near_xy || d.y >= near_xy || d.theta >= c.max_rotation_rad - 0.5 * c.min_step_rad;
}

void Registration::judge() {
  const match::MatchResult& m = climb().result();
  RegistrationResult& r = result_;
  r.evaluations = m.evaluations + centre_evaluations_ + 1;
  r.score = best_score_;
  r.margin = m.has_runner_up ? best_score_ - m.runner_up_score : 0;
  r.found = match::to_pose(best_t_, room_->resolution());
  r.found.theta = hal::wrap_angle(best_t_.theta);
  r.correction = r.found * r.origin.inverse();
  known_overlap(*short_term_, *room_, best_t_, &r.overlap, &r.occupied_agreement,
                &r.occupied_overlap);
  r.occupied_fraction =
      r.occupied_overlap > 0 ? static_cast<double>(r.occupied_agreement) / r.occupied_overlap : 0.0;
  r.agreement = r.overlap > 0 ? static_cast<double>(r.score) / r.overlap : 0.0;
  const bool profiled = half_ > 0 && far_x_ != std::numeric_limits<int>::min();
  if (profiled) {
    r.deficit_x = best_score_ - far_x_;
    r.deficit_y = best_score_ - far_y_;
    const double flat = options_.flat_fraction * best_score_;
    r.flat_x = r.deficit_x < flat;
    r.flat_y = r.deficit_y < flat;
    if (turned_ != std::numeric_limits<int>::min()) r.turned_lead = best_score_ - turned_;
  }
  const double min_margin = options_.min_margin_fraction * r.score;
  if (!m.valid) {
    r.status = RegistrationStatus::kFailed;
  } else if (r.score < options_.min_score || r.agreement < options_.min_agreement ||
             r.occupied_agreement < options_.min_occupied_agreement ||
             r.occupied_fraction < options_.min_occupied_fraction) {
    r.status = RegistrationStatus::kWeak;
  } else if ((r.flat_x && r.flat_y) || r.turned_lead < 0) {
    // Both axes flat, or a higher peak a degree or two off the one the climb stopped on.
    r.status = RegistrationStatus::kAmbiguous;
  } else if (r.flat_x || r.flat_y) {
    // The pinned axis needs its own lead: the best one or more cells off along it.
    const int lead = best_score_ - (r.flat_x ? near_y_ : near_x_);
    if (!options_.partial_corrections || lead < min_margin) {
      r.status = RegistrationStatus::kAmbiguous;
    } else {
      // The flat axis keeps the odometry's value.
      match::CellTransform t = best_t_;
      const match::CellTransform initial = match::from_pose(r.origin, room_->resolution());
      (r.flat_x ? t.x : t.y) = r.flat_x ? initial.x : initial.y;
      r.found = match::to_pose(t, room_->resolution());
      r.found.theta = hal::wrap_angle(t.theta);
      r.correction = r.found * r.origin.inverse();
      r.margin = lead;
      r.status = RegistrationStatus::kPartial;
    }
  } else if (!m.has_runner_up || r.margin < min_margin) {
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
  const match::CellSpan span = match::footprint(rot, t.x, t.y, rec.width(), rec.height(), w, h);
  int n = 0, occ = 0, rec_occ = 0;
  for (int jy = span.y0; jy < span.y1; ++jy) {
    const double v = (jy + 0.5 - 0.5 * h) - t.y;
    for (int jx = span.x0; jx < span.x1; ++jx) {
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
