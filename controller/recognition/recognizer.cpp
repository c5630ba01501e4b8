#include "controller/recognition/recognizer.hpp"

#include <algorithm>
#include <stdexcept>

#include "controller/match/reference_score.hpp"
#include "hal/rng.hpp"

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

void check(const RecognizerOptions& o, const base::OptionCheck& c) {
  c.nested("rotations", o.rotations);
  c.nested("search", o.search);
  c.range("min_agreement", o.min_agreement, 0.0, 1.0);
  c.range("min_margin", o.min_margin, 0, 1 << 24);
  c.range("prior_window_rad", o.prior_window_rad, 0.0, hal::kPi);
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
                       std::optional<double> heading_prior_rad) {
  rec_ = &rec;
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

  // Agreement: of the recognition grid's known cells, the share that land on the same state.
  const int agree = match::reference_score(*rec_, p.grid, best.transform, match::Metric::kKnownOnly);
  const int known = rec_->cell_count() - rec_->count(grid::CellState::kUnknown);
  result_.agreement = known > 0 ? static_cast<double>(agree) / known : 0.0;
  bool flat = false;
  if (options_.profile_cells >= 2) {
    result_.deficit_x = agree - slide_score(p.grid, best.transform, 0);
    result_.deficit_y = agree - slide_score(p.grid, best.transform, 1);
    const double keep = options_.flat_fraction * agree;
    flat = result_.deficit_x < keep || result_.deficit_y < keep;
  }
  if (result_.agreement < options_.min_agreement)
    result_.status = RecognitionStatus::kUnknown;
  else if (result_.margin < options_.min_margin || flat)
    result_.status = RecognitionStatus::kAmbiguous;
  else
    result_.status = RecognitionStatus::kRecognized;
}

}  // namespace magellan::controller::recognition

namespace magellan::controller::recognition {

std::uint64_t Recognizer::state_hash() const {
  hal::Fnv1a h;
  h.add(status_);
  h.add(rotating_);
  h.add(rotation_work_);
  h.add(rotated_.built());
  h.add(search_.status());
  h.add(search_.evaluations());
  h.add(result_.status);
  h.add(result_.place.value);
  h.add(result_.pose_in_room);
  h.add(result_.score);
  h.add(result_.margin);
  return h.value();
}

}  // namespace magellan::controller::recognition
