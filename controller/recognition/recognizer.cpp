#include "controller/recognition/recognizer.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "controller/match/reference_score.hpp"
#include "hal/rng.hpp"

namespace magellan::controller::recognition {

namespace {
// A reference evaluation costs about this many bit-plane evaluations (the work unit).
constexpr std::int64_t kReferenceCost = 256;
}  // namespace

const char* to_string(Ambiguity a) {
  switch (a) {
    case Ambiguity::kNone: return "none";
    case Ambiguity::kPlaceMargin: return "place margin";
    case Ambiguity::kPoseMargin: return "pose margin";
    case Ambiguity::kLookAlike: return "look-alike places";
    case Ambiguity::kWeakEvidence: return "similar places and weak evidence";
    case Ambiguity::kSlides: return "slides along an axis";
  }
  return "?";
}

const char* to_string(RecognitionStatus s) {
  switch (s) {
    case RecognitionStatus::kRecognized: return "recognized";
    case RecognitionStatus::kUnknown: return "unknown";
    case RecognitionStatus::kAmbiguous: return "ambiguous";
    case RecognitionStatus::kNoPlaces: return "no places";
  }
  return "?";
}

void check(const RecognizerOptions& o, const base::OptionCheck& c) {
  c.nested("rotations", o.rotations);
  c.nested("search", o.search);
  c.range("min_agreement", o.min_agreement, 0.0, 1.0);
  c.range("min_margin", o.min_margin, 0, 1 << 24);
  c.range("margin_sigmas", o.margin_sigmas, 0.0, 100.0);
  c.range("prior_window_rad", o.prior_window_rad, 0.0, hal::kPi);
  c.range("alias_distinctness", o.alias_distinctness, 0.0, 1.0);
  c.range("similar_distinctness", o.similar_distinctness, o.alias_distinctness, 1.0);
  c.range("similar_min_agreement", o.similar_min_agreement, 0.0, 1.0);
  c.range("profile_cells", o.profile_cells, 0, 16);
  c.require(o.flat_fraction >= 0.0 && o.flat_fraction < 1.0, "flat_fraction", "must be in [0, 1)");
}

namespace {
match::MultiGridSearchOptions with_capacity(match::MultiGridSearchOptions o, int max_places) {
  o.max_grids = max_places;
  return o;
}
}  // namespace

Recognizer::Recognizer(const RecognizerOptions& options, int max_places, int w, int h)
    : options_(base::validate(options, "recognizer option")),
      rotated_(options.rotations, w, h),
      search_(with_capacity(options.search, max_places), options.rotations.angle_count),
      stored_(static_cast<std::size_t>(max_places)),
      ranking_(static_cast<std::size_t>(max_places)) {}

void Recognizer::start(const grid::EvidenceGrid& rec, const map::WorldMap& map,
                       std::optional<double> heading_prior_rad, const PosePrior& pose_prior) {
  rec_ = &rec;
  prior_ = pose_prior;
  map_ = &map;
  stored_.clear();
  for (const base::PlaceId i : map::places(map)) stored_.push_back(&map.place(i).pooled);
  ranking_.clear();
  rotation_work_ = 0;
  result_ = RecognitionResult{};
  status_ = match::SearchStatus::kRunning;
  rotating_ = false;
  if (stored_.empty()) return finish();
  if (options_.matcher == Matcher::kFast) {
    rotating_ = rotated_.start(
        rec, heading_prior_rad
                 ? rotated_.window_around(*heading_prior_rad, options_.prior_window_rad)
                 : rotated_.all_angles());
    if (!rotating_) return finish();
  } else if (!search_.start_paper(rec, stored_.view(), match::Metric::kThreeState,
                                  match::CellTransform{0.0, 0.0,
                                                       heading_prior_rad.value_or(0.0)})) {
    return finish();
  }
}

match::SearchStatus Recognizer::step(std::int64_t budget) {
  if (status_ != match::SearchStatus::kRunning) return status_;
  // Each slice goes to one stage; what it leaves over waits for the next tick, so the work
  // done is the same at any budget.
  if (rotating_) {
    const int before = rotated_.built();
    const match::SearchStatus st = rotated_.step(budget);
    rotation_work_ += rotated_.built() - before;
    if (st == match::SearchStatus::kDone) {
      rotating_ = false;
      if (!search_.start(rotated_, stored_.view(), match::Metric::kThreeState)) finish();
    }
    return status_;
  }
  if (search_.step(budget) == match::SearchStatus::kDone) finish();
  return status_;
}

void Recognizer::list_candidates(double resolution) {
  const std::span<const int> top = search_.candidates();
  result_.candidate_count = 0;
  for (std::size_t i = 0; i < top.size() && i < static_cast<std::size_t>(kMaxCandidates); ++i) {
    const base::PlaceId id(top[i]);
    const map::Place& p = map_->place(id);
    Candidate& c = result_.candidates[static_cast<std::size_t>(result_.candidate_count++)];
    c.place = id;
    c.room = p.room;
    c.score = search_.lattice_score(top[i]);
    c.pose_in_room = i == 0 ? result_.pose_in_room
                            : p.pose_in_room * match::to_pose(search_.lattice_transform(top[i]), resolution);
  }
}

int Recognizer::slide_score(const grid::EvidenceGrid& place, const match::CellTransform& t, int axis) const {
  int best = 0;
  for (int d = 2; d <= options_.profile_cells; ++d)
    for (const int sign : {-1, 1}) {
      match::CellTransform u = t;
      (axis == 0 ? u.x : u.y) += sign * d;
      best = std::max(best, match::reference_score(*rec_, place, u, match::Metric::kKnownOnly));
    }
  return best;
}

void Recognizer::finish() {
  status_ = match::SearchStatus::kDone;
  const bool searched = !stored_.empty() && search_.status() == match::SearchStatus::kDone;
  result_.evaluations = (searched ? search_.evaluations() : 0) + rotation_work_;
  if (!searched || search_.best_index() < 0) {
    result_.status = RecognitionStatus::kNoPlaces;
    return;
  }
  for (int i = 0; i < static_cast<int>(stored_.size()); ++i)
    ranking_.push_back(PlaceScore{base::PlaceId(i), search_.lattice_score(i)});
  // Best first; ties keep teaching order.
  std::sort(ranking_.begin(), ranking_.end(), [](const PlaceScore& a, const PlaceScore& b) {
    return a.score != b.score ? a.score > b.score : a.place < b.place;  // no stable_sort buffer
  });

  const match::MatchResult& best = search_.best();
  const base::PlaceId best_place(search_.best_index());
  const map::Place& p = map_->place(best_place);
  result_.place = best_place;
  result_.room = p.room;
  result_.pose_in_place = match::to_pose(best.transform, p.grid.resolution());
  result_.pose_in_room = p.pose_in_room * result_.pose_in_place;
  result_.score = best.score;
  result_.place_margin = stored_.size() > 1 ? search_.place_margin() : best.score;
  result_.pose_margin = best.has_runner_up ? best.margin : best.score;
  result_.margin = std::min(result_.place_margin, result_.pose_margin);
  list_candidates(p.grid.resolution());
  result_.uncertainty = pose_uncertainty(*rec_, p.grid, best.transform, options_.min_margin,
                                         p.pose_in_room.theta, options_.uncertainty);
  result_.evaluations += result_.uncertainty.evaluations * kReferenceCost;

  // Agreement: of the recognition grid's known cells, the share that land on the same state.
  const int agree = match::reference_score(*rec_, p.grid, best.transform, match::Metric::kKnownOnly);
  const int known = rec_->cell_count() - rec_->count(grid::CellState::kUnknown);
  result_.known = known;
  result_.agreement = known > 0 ? static_cast<double>(agree) / known : 0.0;
  bool flat = false;
  if (options_.profile_cells >= 2) {
    result_.deficit_x = agree - slide_score(p.grid, best.transform, 0);
    result_.deficit_y = agree - slide_score(p.grid, best.transform, 1);
    const double keep = options_.flat_fraction * agree;
    flat = result_.deficit_x < keep || result_.deficit_y < keep;
  }
  // The lead a margin needs grows with the evidence the best place does not explain.
  const double noise = std::sqrt(static_cast<double>(std::max(0, known - agree)));
  result_.margin_needed = std::max(options_.min_margin, static_cast<int>(std::ceil(options_.margin_sigmas * noise)));
  result_.status = RecognitionStatus::kAmbiguous;
  if (result_.agreement < options_.min_agreement)
    result_.status = RecognitionStatus::kUnknown;
  else if (list_look_alikes())
    result_.ambiguity = Ambiguity::kLookAlike;
  else if (result_.place_margin < result_.margin_needed)
    result_.ambiguity = Ambiguity::kPlaceMargin;
  else if (result_.agreement < options_.similar_min_agreement && similar_candidate())
    result_.ambiguity = Ambiguity::kWeakEvidence;
  else if (result_.pose_margin < result_.margin_needed)
    result_.ambiguity = Ambiguity::kPoseMargin;
  else if (flat)
    result_.ambiguity = Ambiguity::kSlides;
  else
    result_.status = RecognitionStatus::kRecognized;
  if (result_.status == RecognitionStatus::kAmbiguous && prior_.known) resolve_with_prior();
}

void Recognizer::resolve_with_prior() {
  int chosen = -1, consistent = 0;
  for (int i = 0; i < result_.candidate_count; ++i) {
    const Candidate& c = result_.candidates[static_cast<std::size_t>(i)];
    const auto to_prior = map_->transform_between(c.room, prior_.room);
    if (!to_prior) continue;  // a room not joined to the prior's: cannot be compared
    const hal::Pose2 p = *to_prior * c.pose_in_room;
    const double d = std::hypot(p.x - prior_.pose.x, p.y - prior_.pose.y);
    const double dth = std::abs(hal::wrap_angle(p.theta - prior_.pose.theta));
    if (d <= 3.0 * prior_.sigma_m && dth <= 3.0 * prior_.sigma_rad) {
      ++consistent;
      chosen = i;
    }
  }
  if (consistent != 1) return;
  const Candidate c = result_.candidates[static_cast<std::size_t>(chosen)];
  result_.status = RecognitionStatus::kRecognized;
  result_.resolved_by_prior = true;
  if (chosen == 0) return;
  const map::Place& p = map_->place(c.place);
  result_.place = c.place;
  result_.room = c.room;
  result_.pose_in_room = c.pose_in_room;
  result_.pose_in_place = p.pose_in_room.inverse() * c.pose_in_room;
  if (c.score >= 0) result_.score = c.score;
  // The chosen one first, the others after it in their order.
  for (int i = chosen; i > 0; --i) std::swap(result_.candidates[static_cast<std::size_t>(i)], result_.candidates[static_cast<std::size_t>(i - 1)]);
}

void Recognizer::add_look_alike(base::PlaceId other, const hal::Pose2& best_in_other) {
  for (int i = 0; i < result_.candidate_count; ++i) {
    Candidate& c = result_.candidates[static_cast<std::size_t>(i)];
    if (c.place == other) {
      c.look_alike = true;
      return;
    }
  }
  if (result_.candidate_count == kMaxCandidates) return;
  const map::Place& o = map_->place(other);
  Candidate& c = result_.candidates[static_cast<std::size_t>(result_.candidate_count++)];
  c.place = other;
  c.room = o.room;
  c.score = -1;
  // The robot in the other place's grid, through the transform teaching found between them.
  c.pose_in_room = o.pose_in_room * (best_in_other * result_.pose_in_place);
  c.look_alike = true;
}

bool Recognizer::similar_candidate() const {
  // The danger is a sweep at X that the best place B explains: how much of X's evidence B
  // lacks or contradicts is X's distinctness from B.
  for (int i = 1; i < result_.candidate_count; ++i) {
    const base::PlaceId x = result_.candidates[static_cast<std::size_t>(i)].place;
    const map::Similarity* xb = map_->place(x).similarity_to(result_.place);
    if (xb && xb->distinctness() < options_.similar_distinctness) return true;
  }
  return false;
}

bool Recognizer::list_look_alikes() {
  const base::PlaceId best = result_.place;
  const map::Place& b = map_->place(best);
  bool any = false;
  // Alike one way or the other: the best place's evidence explained by another's grid, or
  // another's by the best's.
  for (const base::PlaceId x : map::places(*map_)) {
    if (x == best) continue;
    const map::Similarity* bx = b.similarity_to(x);
    const map::Similarity* xb = map_->place(x).similarity_to(best);
    const bool alike = (bx && bx->distinctness() < options_.alias_distinctness) ||
                       (xb && xb->distinctness() < options_.alias_distinctness);
    if (!alike) continue;
    any = true;
    add_look_alike(x, bx ? bx->transform : xb->transform.inverse());
  }
  return any;
}

}  // namespace magellan::controller::recognition

namespace magellan::controller::recognition {

std::uint64_t Recognizer::state_hash() const {
  hal::Fnv1a h;
  h.add(status_);
  h.add(rotating_);
  h.add(rotation_work_);
  h.add(rotated_.built());
  h.add(search_.progress_hash());
  h.add(result_.status);
  h.add(result_.place.value);
  h.add(result_.pose_in_room);
  h.add(result_.score);
  h.add(result_.margin);
  return h.value();
}

}  // namespace magellan::controller::recognition
