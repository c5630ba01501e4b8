// Place recognition (paper 2.3) as a bounded job: the recognition grid is matched against
// every stored place grid, a slice of work per tick, and the places are ranked. The best
// transform becomes a pose in that place's room frame; below the score and margin thresholds
// the answer is "unknown" or "ambiguous" rather than a guess.
//
// Two matchers: the paper's hill climb from a heading prior (it needed the heading to +-5 deg,
// footnote 3), and the fast global search over 360 deg with no prior (match/global_search.hpp).
// The result never depends on how the work was sliced.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <span>

#include "controller/base/fixed_vector.hpp"
#include "controller/base/ids.hpp"
#include "controller/map/world_map.hpp"
#include "controller/match/multi_grid_search.hpp"
#include "controller/match/rotated_grid_set.hpp"
#include "controller/recognition/pose_uncertainty.hpp"

namespace magellan::controller::recognition {

enum class Matcher : std::uint8_t {
  kFast = 0,   // bit-plane branch-and-bound over 360 deg, then hill-climb refinement
  kPaper = 1,  // the paper's hill climb from the heading prior, per place
};

enum class RecognitionStatus : std::uint8_t {
  kRecognized = 0,
  kUnknown = 1,    // the best match explains too little of what the robot sees
  kAmbiguous = 2,  // another place or pose scores nearly as well
  kNoPlaces = 3,   // nothing taught yet
};

const char* to_string(RecognitionStatus s);

struct RecognizerOptions {
  Matcher matcher = Matcher::kFast;
  match::RotatedGridSetOptions rotations;  // angles precomputed for the fast matcher
  // Per-grid window, runner-up rule and refinement (search), and the paper's climb (paper).
  match::MultiGridSearchOptions search;
  // Known recognition cells that must agree with the stored grid at the best transform
  // (fraction of the recognition grid's known cells) for the answer not to be "unknown".
  double min_agreement = 0.55;
  // Score lead of the best place over the next place, and of the best pose over a distinct
  // pose of the same place, below which the answer is "ambiguous" (cells).
  int min_margin = 25;
  // ... and below margin_sigmas times the noise of the evidence the best place does not
  // explain: sqrt(d), d the known recognition cells that disagree with the best place at the
  // answer's pose. Each such cell (a person's trail, an echo, furniture moved) may move two
  // candidates' scores apart by about a cell, independently of the others; a lead within
  // three standard deviations of that sum is a tie (docs/recognition.md).
  double margin_sigmas = 3.0;
  // Look-alike places (map::Similarity, measured at teaching): two places whose grids match
  // so well that the share of either's evidence the other lacks or contradicts is below this
  // cannot be told apart by a sweep -- a person in the way, a sonar echo or a teaching
  // artefact decides between them, and margins of hundreds of cells arise from that alone
  // (docs/recognition.md) -- so an answer among them is ambiguous and lists them, whatever
  // the margin. Between the most alike places of the two built-in labs (0.52 and up) and the
  // look-alikes of the test worlds (0.45 and below).
  double alias_distinctness = 0.5;
  // A candidate less alike than that, but whose evidence the best place still explains for
  // the most part (its distinctness from the best below this), is told apart only by a sweep
  // that explains most of what it saw: below similar_min_agreement the answer is ambiguous
  // (a person in front of the sensors, docs/recognition.md).
  double similar_distinctness = 0.6;
  double similar_min_agreement = 0.75;
  // How well each axis of the answer's pose is pinned (covariance, flat axes).
  PoseUncertaintyOptions uncertainty;
  // Fast matcher given a heading prior: headings searched either side of it (the paper's
  // +-5 deg, and a degree more for the refinement to settle in).
  double prior_window_rad = hal::deg_to_rad(6.0);
  // The corridor test of registration (RegistrationOptions::profile_cells) applied to the
  // answer: the known cells that agree are counted at whole-cell slides of 2 to profile_cells
  // cells along the place grid's x and y; an axis along which a slide keeps all but
  // flat_fraction of the agreement is flat -- the grids slide along a corridor, the position
  // along it is not pinned -- and the answer is ambiguous. 0: off (a turret sweep sees all
  // round; a laser fixed to the base, recognizing from a stretch of travel along a corridor,
  // needs it: docs/carmen.md).
  int profile_cells = 0;
  double flat_fraction = 0.01;

};

// Limits of every field (base::OptionCheck).
void check(const RecognizerOptions& o, const base::OptionCheck& c);

struct PlaceScore {
  base::PlaceId place;
  // Lattice score against that place when it is one of the two best (fast matcher), or the
  // climb's score (paper matcher); -1 when it was only shown not to be among the two best.
  int score = -1;
};

// Most candidates an answer lists (the best places, best first, then their look-alikes).
inline constexpr int kMaxCandidates = 6;

// One of the places the recognition grid matched best, with its lattice score and the pose
// the robot would have there (the best one's refined).
struct Candidate {
  base::PlaceId place;
  base::RoomId room;
  int score = -1;  // lattice score; -1 for a look-alike the search did not score exactly
  hal::Pose2 pose_in_room;
  bool look_alike = false;  // a look-alike of the best place (alias_distinctness)
};

// Why an answer is ambiguous.
enum class Ambiguity : std::uint8_t {
  kNone = 0,
  kPlaceMargin = 1,  // another place scores within margin_needed of the best
  kPoseMargin = 2,   // another heading in the best place does
  kLookAlike = 3,    // the best place has look-alikes (alias_distinctness)
  kWeakEvidence = 4, // similar places, and the sweep explains too little to choose
  kSlides = 5,       // the answer slides along an axis (the corridor profile, when on)
};
const char* to_string(Ambiguity a);

struct RecognitionResult {
  RecognitionStatus status = RecognitionStatus::kNoPlaces;
  base::PlaceId place;          // best place
  base::RoomId room;            // its room
  hal::Pose2 pose_in_place;     // the robot (recognition grid origin) in the place grid frame
  hal::Pose2 pose_in_room;      // the same in the room frame
  int score = 0;               // refined score against the best place
  int place_margin = 0;        // best place's lattice score minus the next place's
  int pose_margin = 0;         // best pose's lead over a distinct heading in the same place
  int margin = 0;              // the smaller of the two: how clear the answer is
  int margin_needed = 0;       // the lead either margin needs (min_margin, margin_sigmas)
  double agreement = 0.0;       // fraction of the recognition grid's known cells that agree
  // Agreement lost by the best slide along the place grid's x (y) axis (profile_cells); -1
  // without a profile. An axis is flat when this is under flat_fraction of the agreement.
  int deficit_x = -1, deficit_y = -1;
  std::int64_t evaluations = 0; // all places, all kinds
  int known = 0;                // known cells of the recognition grid
  Ambiguity ambiguity = Ambiguity::kNone;
  // The answer was ambiguous and the pose prior chose the one consistent candidate: place,
  // room and pose_in_room are that candidate's.
  bool resolved_by_prior = false;
  // How well the pose is pinned along each axis, in the room frame (flat: a corridor).
  PoseUncertainty uncertainty;
  // The best places, best first (the first is `place`); for an ambiguous answer, those the
  // robot may be at.
  std::array<Candidate, kMaxCandidates> candidates{};
  int candidate_count = 0;
};

// Where the robot believes it is (the last place and odometry since): with it an ambiguous
// answer resolves to the one candidate consistent with it.
struct PosePrior {
  bool known = false;
  base::RoomId room;
  hal::Pose2 pose;        // in that room's frame
  double sigma_m = 0.5;   // translation uncertainty; candidates within 3 sigma are consistent
  double sigma_rad = 0.26;  // heading uncertainty (15 deg); within 3 sigma
};

class Recognizer {
 public:
  Recognizer(const RecognizerOptions& options, int max_places, int grid_width, int grid_height);
  Recognizer(const Recognizer&) = delete;
  Recognizer& operator=(const Recognizer&) = delete;

  // Begins matching `rec` against every place of `map` (both borrowed until done).
  // heading_prior_rad, when known: expected rotation of the recognition grid relative to the
  // place grids. The paper matcher starts there (at 0 without one); the fast matcher then
  // searches only within prior_window_rad of it (all 360 deg without one).
  // With a pose prior, an ambiguous answer with exactly one candidate consistent with it is
  // resolved to that candidate (resolved_by_prior).
  void start(const grid::EvidenceGrid& rec, const map::WorldMap& map,
             std::optional<double> heading_prior_rad, const PosePrior& pose_prior = {});
  // Spends at most `budget` work units (match evaluations, rotated copies).
  match::SearchStatus step(std::int64_t budget);
  match::SearchStatus status() const { return status_; }
  const RecognitionResult& result() const { return result_; }
  // Places by score, best first (valid once done).
  std::span<const PlaceScore> ranking() const { return ranking_.view(); }
  const RecognizerOptions& options() const { return options_; }
  // Hash of the job's progress (stage, work spent) and its last result.
  std::uint64_t state_hash() const;

 private:
  void finish();
  void list_candidates(double resolution);
  // Adds the best place's look-alikes to the candidates; true when it has any.
  bool list_look_alikes();
  // Whether a place similar to the best (similar_distinctness) is among the candidates.
  bool similar_candidate() const;
  // An ambiguous answer with exactly one candidate within the prior's gate becomes that one.
  void resolve_with_prior();
  void add_look_alike(base::PlaceId other, const hal::Pose2& best_in_other);
  // The best known-only score at slides of 2 to profile_cells cells along one axis of `place`.
  int slide_score(const grid::EvidenceGrid& place, const match::CellTransform& t, int axis) const;

  RecognizerOptions options_;
  match::RotatedGridSet rotated_;
  match::MultiGridSearch search_;
  base::FixedVector<const match::PooledGrid*> stored_;
  base::FixedVector<PlaceScore> ranking_;
  const grid::EvidenceGrid* rec_ = nullptr;
  const map::WorldMap* map_ = nullptr;
  bool rotating_ = false;
  match::SearchStatus status_ = match::SearchStatus::kIdle;
  std::int64_t rotation_work_ = 0;
  RecognitionResult result_;
  PosePrior prior_;
};

}  // namespace magellan::controller::recognition
