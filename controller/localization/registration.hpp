// Registration of a mature short-term grid against the active room grid (paper 2.4): the
// paper's hill climb within +-6 in and +-2 deg on the metric in which unknown cells never
// score, run as a bounded job sliced across ticks, then judged. A weak, ambiguous or
// featureless match is rejected and yields no correction, so a bad grid cannot move the pose.
#pragma once

#include <cstdint>

#include "controller/base/option_check.hpp"
#include "controller/base/units.hpp"
#include "controller/grid/evidence_grid.hpp"
#include "controller/match/hill_climb.hpp"
#include "controller/match/match_types.hpp"
#include "hal/geometry.hpp"

namespace magellan::controller::localization {

inline match::HillClimbOptions paper_registration_climb() {
  match::HillClimbOptions c;  // its defaults are the +-6 in / +-2 deg bounds of paper 2.4
  // A strict climb: stepping sideways across a plateau moves to the first equal neighbour in
  // a fixed order (+x before -x, +theta before -theta), which biases every registration the
  // same way; the plateau is centred after the climb instead (centre_steps).
  c.sideways_moves = 0;
  return c;
}

inline match::HillClimbOptions recovery_registration_climb() {
  match::HillClimbOptions c = paper_registration_climb();
  c.max_offset_m = base::inches(18);           // +-18 in
  c.max_rotation_rad = hal::deg_to_rad(6.0);   // +-6 deg
  c.initial_step_m = 2.0 * c.initial_step_m;   // two cells
  c.initial_step_rad = hal::deg_to_rad(2.0);
  return c;
}

struct RegistrationOptions {
  // The paper's search within +-6 in / +-2 deg (paper 2.4).
  match::HillClimbOptions climb = paper_registration_climb();
  // After `recovery_after` registrations in a row were rejected as weak, ambiguous or failed
  // (not featureless), the pose error may exceed the paper's bounds; the next registration
  // searches within these wider bounds instead, with the same acceptance tests.
  match::HillClimbOptions recovery_climb = recovery_registration_climb();
  // The score of nearest-cell matching is flat over a range of transforms around the best
  // (a plateau a cell or a degree wide), and a climb stops at the plateau's near edge, on the
  // side the pose error came from; odometry drifts one way, so the estimate lagged behind it
  // by half a plateau. After the climb, the search walks up to this many of its finest steps
  // each way along x, y and theta and takes the middle of the plateau. 0: off.
  int centre_steps = 12;
  // Work units one per-cell reference evaluation costs against job_budget_per_tick (a 128 x
  // 128 reference evaluation costs about as much as this many bit-plane evaluations).
  std::int64_t evaluation_cost = 256;
  // A short-term grid with fewer occupied cells than this has nothing to register on.
  int min_occupied_cells = 60;
  // Best score (cells that agree, both occupied or both free) needed to accept.
  int min_score = 400;
  // Fraction of the cells known in both grids under the found transform that must agree: a
  // grid of the wrong room overlaps known cells but disagrees on many of them.
  double min_agreement = 0.90;
  // Lead over the runner-up (a transform one cell or one degree away) as a fraction of the
  // best score; below it the match is ambiguous (a corridor, a featureless stretch).
  double min_margin_fraction = 0.004;
  // Occupied cells that must agree (both occupied): free space alone does not pin a pose.
  int min_occupied_agreement = 25;
  // Fraction of the short-term grid's occupied cells over known room cells that land on
  // occupied room cells: the walls it saw must be the room's walls. Free space agrees between
  // most rooms; this is what tells a wrong room's grid apart.
  double min_occupied_fraction = 0.45;
  // When the best transform lies on the search bound and a transform beyond it scores higher,
  // accept the bounded offset as a partial correction towards the better match instead of
  // rejecting it as ambiguous. Off by default: in a corridor the score keeps rising along the
  // corridor beyond the bound with the pose a couple of inches off, and the partial
  // corrections push it off by inches at a time (docs/localization.md); the widened recovery
  // search after rejections in a row (LocalizerOptions::recovery_after) brings a large error
  // back instead.
  bool accept_at_bound = false;
  // After centring, the score is sampled at whole-cell translations around the best (at its
  // rotation), out to profile_cells or the search bound, whichever is larger. An axis is flat
  // when a translation two or more cells away along it scores within flat_fraction of the
  // best: the grids slide along that axis (a corridor) and the offset found along it is noise
  // or an alias. In the Stanford hallway the recovery search took 1 in errors to 15 in that
  // way, with every single-grid test passed. 0: no profile, no flat axes.
  int profile_cells = 2;
  double flat_fraction = 0.01;
  // With one axis flat and the other not, correct the other axis and the heading only
  // (kPartial) instead of rejecting the match; both flat: ambiguous.
  bool partial_corrections = true;
  // The profile also scores the 3 x 3 cells around the best turned by -2, -1, +1 and +2
  // turned_step_rad (36 samples). One scoring above the best means the climb stopped on a
  // lower peak -- started a degree or so off, it turned the wrong way -- and the match is
  // ambiguous: no correction rather than a wrong heading.
  bool turned_profile = true;
  double turned_step_rad = hal::deg_to_rad(1.0);
};

// Limits of every field (base::OptionCheck).
void check(const RegistrationOptions& o, const base::OptionCheck& c);

enum class RegistrationStatus : std::uint8_t {
  kAccepted = 0,
  kFeatureless = 1,  // too few occupied cells in the short-term grid
  kWeak = 2,         // score, agreement or occupied agreement below the thresholds
  kAmbiguous = 3,    // margin over the runner-up below the threshold
  kFailed = 4,       // the grids could not be matched (geometry differs)
  kAtBound = 5,      // accepted: a partial correction at the search bound (see options)
  kPartial = 6,      // accepted along the one pinned axis and in heading (see options)
};

const char* to_string(RegistrationStatus s);

struct RegistrationResult {
  RegistrationStatus status = RegistrationStatus::kFailed;
  hal::Pose2 origin;      // short-term grid origin by odometry (room frame)
  hal::Pose2 found;       // the origin's pose the registration found (room frame)
  // Correction to compose on the left of any odometry pose of that frame: found * origin^-1.
  hal::Pose2 correction;
  int score = 0;
  int margin = 0;
  int overlap = 0;             // cells known in both grids under the found transform
  int occupied_agreement = 0;  // of the agreeing cells, those occupied in both
  int occupied_overlap = 0;    // short-term occupied cells over known room cells
  double occupied_fraction = 0.0;  // occupied_agreement / occupied_overlap
  double agreement = 0.0;      // score / overlap
  std::int64_t evaluations = 0;
  bool recovery = false;       // searched within the recovery bounds
  // Best score minus the best score two or more cells away along the room grid's x (y) axis,
  // from the profile (RegistrationOptions::profile_cells); a flat axis is one whose deficit
  // is below flat_fraction of the score. Without a profile: deficits 0, no axis flat.
  int deficit_x = 0, deficit_y = 0;
  bool flat_x = false, flat_y = false;
  // Best score minus the best of the turned samples (turned_profile); negative: ambiguous.
  int turned_lead = 0;
  bool accepted() const {
    return status == RegistrationStatus::kAccepted || status == RegistrationStatus::kAtBound ||
           status == RegistrationStatus::kPartial;
  }
};

class Registration {
 public:
  // Reserves the hill climb's history. Throws std::invalid_argument on invalid options.
  explicit Registration(const RegistrationOptions& options);
  Registration(const Registration&) = delete;
  Registration& operator=(const Registration&) = delete;

  // Begins registering `short_term` (centred on `origin`, the odometry pose where it was
  // started, in the room frame) against `room` (centred on the room frame). The grids are
  // borrowed and must stay unchanged until the job is done.
  // With `recovery`, the search uses recovery_climb's wider bounds.
  void start(const grid::EvidenceGrid& short_term, const grid::EvidenceGrid& room,
             const hal::Pose2& origin, bool recovery = false);
  // Spends at most `work_budget` work units; the result does not depend on the slicing.
  match::SearchStatus step(std::int64_t work_budget);
  bool running() const { return status_ == match::SearchStatus::kRunning; }
  const RegistrationResult& result() const { return result_; }
  const RegistrationOptions& options() const { return options_; }

 private:
  void judge();
  bool at_bound(const match::CellTransform& t) const;
  bool inside(const match::CellTransform& t) const;  // within the search bounds
  // |t - the initial transform| per component (cells, cells, rad).
  match::CellTransform offset(const match::CellTransform& t) const;
  void begin_centring();
  void centre_step();
  void begin_profile();
  void profile_step();
  match::CellTransform along(int axis, double steps) const;

  // The search of this registration: the recovery bounds when result_.recovery.
  match::HillClimb& climb() { return result_.recovery ? wide_ : climb_; }
  const match::HillClimbOptions& climb_options() const {
    return result_.recovery ? options_.recovery_climb : options_.climb;
  }

  RegistrationOptions options_;
  match::HillClimb climb_;
  match::HillClimb wide_;
  // Centring on the plateau of the best score (see RegistrationOptions::centre_steps).
  bool centring_ = false;
  match::CellTransform centre_, best_t_;
  int best_score_ = 0;
  int axis_ = 0, dir_ = 1, k_ = 0, lo_ = 0, hi_ = 0;
  std::int64_t centre_evaluations_ = 0;
  // The profile around the best (see RegistrationOptions::profile_cells): the next sample, the
  // square's half-width in cells, and the best score two or more cells away along x, along y,
  // and one or more cells away along x, along y.
  static constexpr int kTurnedSamples = 36;
  bool profiling_ = false;
  int sample_ = 0, half_ = 0;
  int far_x_ = 0, far_y_ = 0, near_x_ = 0, near_y_ = 0, turned_ = 0;
  const grid::EvidenceGrid* short_term_ = nullptr;
  const grid::EvidenceGrid* room_ = nullptr;
  match::SearchStatus status_ = match::SearchStatus::kIdle;
  RegistrationResult result_;
};

// Cells known in both grids under t (cells of `stored`, rad); of the agreeing ones, those
// occupied in both; and the cells of `rec` occupied over known stored cells. Same cell
// mapping as the reference score.
void known_overlap(const grid::EvidenceGrid& rec, const grid::EvidenceGrid& stored,
                   const match::CellTransform& t, int* overlap, int* occupied_agreement,
                   int* occupied_overlap);

}  // namespace magellan::controller::localization
