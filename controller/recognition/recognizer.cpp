#include "controller/recognition/recognizer.hpp"

#include <algorithm>
#include <stdexcept>

#include "controller/match/reference_score.hpp"

namespace magellan::controller::recognition {

const char* to_string(RecognitionStatus s) {
  switch (s) {
    case RecognitionStatus::kRecognized: return "recognized";
    case RecognitionStatus::kUnknown: return "unknown";
    case RecognitionStatus::kAmbiguous: return "ambiguous";
    case RecognitionStatus::kNoPlaces: return "no places";
  }
  return "?";
}

match::HillClimbOptions RecognizerOptions::paper_hill_climb_defaults() {
  // The paper's search: from the prior, a cell and a degree at a time, halving to an eighth;
  // wide bounds, since the robot only starts "near the centre" of a place.
  match::HillClimbOptions o;
  o.initial_step_m = 2 * 15.24 / 128.0;
  o.initial_step_rad = hal::deg_to_rad(2.0);
  o.min_step_m = 15.24 / 1024.0;
  o.min_step_rad = hal::deg_to_rad(0.125);
  o.max_offset_m = 1.0;
  o.max_rotation_rad = hal::deg_to_rad(30.0);
  o.max_evaluations = 2000;
  return o;
}

void RecognizerOptions::validate() const {
  if (const char* e = match::validate(rotations)) throw std::invalid_argument(e);
  if (const char* e = match::validate(global)) throw std::invalid_argument(e);
  if (const char* e = match::validate(paper)) throw std::invalid_argument(e);
  if (!(min_agreement >= 0.0 && min_agreement <= 1.0))
    throw std::invalid_argument("recognizer min_agreement must be in [0, 1]");
  if (min_margin < 0) throw std::invalid_argument("recognizer min_margin must be >= 0");
}

namespace {
const RecognizerOptions& validated(const RecognizerOptions& o) {
  o.validate();
  return o;
}
}  // namespace

Recognizer::Recognizer(const RecognizerOptions& options, int max_places, int w, int h)
    : options_(validated(options)),
      rotated_(options.rotations, w, h),
      global_(options.global, options.rotations.angle_count),
      paper_(options.paper) {
  ranking_.reserve(static_cast<std::size_t>(max_places));
}

void Recognizer::start(const grid::EvidenceGrid& rec, const core::WorldMap& map,
                       double heading_prior_rad) {
  rec_ = &rec;
  map_ = &map;
  heading_prior_ = heading_prior_rad;
  ranking_.clear();
  place_ = 0;
  place_started_ = false;
  evaluations_ = 0;
  result_ = RecognitionResult{};
  status_ = match::SearchStatus::kRunning;
  rotating_ = options_.matcher == Matcher::kFast && map.place_count() > 0;
  if (rotating_) rotated_.start(rec);
  if (map.place_count() == 0) finish();
}

void Recognizer::start_place() {
  const core::Place& p = map_->place(place_);
  if (options_.matcher == Matcher::kFast) {
    global_.start(rotated_, p.pooled, match::Metric::kThreeState);
  } else {
    paper_.start(*rec_, p.grid, match::Metric::kThreeState,
                 match::CellTransform{0.0, 0.0, heading_prior_});
  }
  place_started_ = true;
}

void Recognizer::finish_place(const match::MatchResult& r) {
  PlaceScore s;
  s.place = place_;
  s.score = r.valid ? r.score : 0;
  s.within_margin = r.has_runner_up ? r.margin : r.score;
  s.transform = r.transform;
  s.evaluations = r.evaluations;
  evaluations_ += r.evaluations;
  ranking_.push_back(s);
  place_started_ = false;
  ++place_;
}

match::SearchStatus Recognizer::step(std::int64_t budget) {
  if (status_ != match::SearchStatus::kRunning) return status_;
  while (budget > 0 && status_ == match::SearchStatus::kRunning) {
    // Each sub-job spends at most the slice; what it leaves over waits for the next tick, so
    // a slice never runs two kinds of work and the order of work is the same at any budget.
    if (rotating_) {
      if (rotated_.step(budget) == match::SearchStatus::kDone) rotating_ = false;
      break;
    }
    if (place_ >= map_->place_count()) {
      finish();
      break;
    }
    if (!place_started_) start_place();
    const match::SearchStatus st =
        options_.matcher == Matcher::kFast ? global_.step(budget) : paper_.step(budget);
    if (st != match::SearchStatus::kRunning)
      finish_place(options_.matcher == Matcher::kFast ? global_.result() : paper_.result());
    if (place_ >= map_->place_count()) finish();
    break;
  }
  return status_;
}

void Recognizer::finish() {
  status_ = match::SearchStatus::kDone;
  result_.evaluations = evaluations_;
  if (ranking_.empty()) {
    result_.status = RecognitionStatus::kNoPlaces;
    return;
  }
  // Best first; ties keep the earlier place (stable order of teaching).
  std::stable_sort(ranking_.begin(), ranking_.end(),
                   [](const PlaceScore& a, const PlaceScore& b) { return a.score > b.score; });
  const PlaceScore& best = ranking_.front();
  const core::Place& p = map_->place(best.place);
  const double res = p.grid.resolution();
  result_.place = best.place;
  result_.room = p.room;
  result_.pose_in_place = match::to_pose(best.transform, res);
  result_.pose_in_room = p.pose_in_room * result_.pose_in_place;
  result_.score = best.score;
  const int next_place = ranking_.size() > 1 ? ranking_[1].score : 0;
  const int place_margin = best.score - next_place;
  result_.margin = std::min(place_margin, best.within_margin);
  result_.runner_up_score = best.score - result_.margin;

  // Agreement: of the recognition grid's known cells, how many land on the same known state.
  const int agree = match::reference_score(*rec_, p.grid, best.transform, match::Metric::kKnownOnly);
  const int known = rec_->cell_count() - rec_->count(grid::CellState::kUnknown);
  result_.agreement = known > 0 ? static_cast<double>(agree) / known : 0.0;
  if (result_.agreement < options_.min_agreement)
    result_.status = RecognitionStatus::kUnknown;
  else if (result_.margin < options_.min_margin)
    result_.status = RecognitionStatus::kAmbiguous;
  else
    result_.status = RecognitionStatus::kRecognized;
}

}  // namespace magellan::controller::recognition
