#include "controller/recognition/similarity_job.hpp"

#include <algorithm>
#include <cstring>

#include "hal/rng.hpp"

namespace magellan::controller::recognition {

SimilarityJob::SimilarityJob(const match::RotatedGridSetOptions& rotations,
                             const match::GlobalSearchOptions& search, int max_places, int w, int h)
    : max_places_(max_places),
      stale_(static_cast<std::size_t>(max_places) * static_cast<std::size_t>(max_places)),
      rotated_(rotations, w, h),
      search_(search, rotations.angle_count) {
  stale_.assign(stale_.capacity(), 0);
}

void SimilarityJob::set_stale(int a, int b, bool v) {
  std::uint8_t& s = stale_[static_cast<std::size_t>(a * max_places_ + b)];
  pending_ += static_cast<int>(v) - static_cast<int>(s);
  s = v ? 1 : 0;
}

void SimilarityJob::place_changed(base::PlaceId p, int place_count) {
  for (int q = 0; q < place_count; ++q) {
    if (q == p.value) continue;
    set_stale(p.value, q, true);
    set_stale(q, p.value, true);
  }
  if (row_ == p.value || col_ == p.value) row_ = col_ = -1, rotating_ = false;  // start again
}

void SimilarityJob::stale_where_incomplete(const map::WorldMap& map) {
  for (const base::PlaceId a : map::places(map)) {
    if (map.place(a).similarity_complete) continue;
    for (const base::PlaceId b : map::places(map))
      if (a != b) set_stale(a.value, b.value, true);
  }
}

bool SimilarityJob::row_has_stale(int a, int n) const {
  for (int b = 0; b < n; ++b)
    if (stale(a, b)) return true;
  return false;
}

void SimilarityJob::record(map::WorldMap& map) {
  const map::Place& pa = map.place(base::PlaceId(row_));
  const match::MatchResult& r = search_.result();
  map::Similarity s;
  s.other = base::PlaceId(col_);
  s.score = r.score;
  s.self_score = pa.grid.cell_count();
  s.known = pa.grid.cell_count() - pa.grid.count(grid::CellState::kUnknown);
  s.transform = r.pose;
  map.set_similarity(base::PlaceId(row_), s);
  set_stale(row_, col_, false);
  col_ = -1;
}

base::PlaceId SimilarityJob::step(map::WorldMap& map, std::int64_t budget) {
  const int n = map.place_count();
  std::int64_t used = 0;
  while (used < budget) {
    if (rotating_) {
      const int before = rotated_.built();
      const match::SearchStatus st = rotated_.step(budget - used);
      used += rotated_.built() - before;
      if (st != match::SearchStatus::kDone) break;
      rotating_ = false;
      continue;
    }
    if (col_ >= 0) {  // a search in progress
      const std::int64_t before = search_.evaluations_so_far();
      const match::SearchStatus st = search_.step(budget - used);
      used += search_.evaluations_so_far() - before;
      if (st != match::SearchStatus::kDone) break;
      record(map);
      continue;
    }
    if (row_ >= 0 && !row_has_stale(row_, n)) {  // the row is complete
      const base::PlaceId a(row_);
      map.set_similarity_complete(a, true);
      row_ = -1;
      return a;
    }
    if (row_ >= 0) {  // the row's next stale pair
      int b = 0;
      while (!stale(row_, b)) ++b;
      match::GlobalSearch::Request q;
      q.best_only = true;
      if (search_.start(rotated_, map.place(base::PlaceId(b)).pooled, q))
        col_ = b;
      else
        set_stale(row_, b, false);  // grids that cannot be matched have nothing in common
      continue;
    }
    if (pending_ == 0) break;
    for (int a = 0; a < n && row_ < 0; ++a)  // the first row with a stale pair
      if (row_has_stale(a, n)) row_ = a;
    if (row_ < 0) break;
    rotating_ = rotated_.start(map.place(base::PlaceId(row_)).grid);
    if (!rotating_)
      for (int b = 0; b < n; ++b) set_stale(row_, b, false);  // a grid that cannot be rotated
  }
  return base::PlaceId{};
}

std::uint64_t SimilarityJob::state_hash() const {
  hal::Fnv1a h;
  h.add(pending_);
  h.add(row_);
  h.add(col_);
  h.add(rotating_);
  h.add(rotated_.built());
  h.add(search_.evaluations_so_far());
  // The stale pairs' indices; eight flags a step past the runs of none (a recorder hashes
  // this every tick, and the matrix is max_places squared).
  const std::uint8_t* flags = stale_.data();
  const std::size_t n = stale_.size();
  for (std::size_t i = 0; i < n; i += 8) {
    std::uint64_t word = 0;
    std::memcpy(&word, flags + i, std::min<std::size_t>(8, n - i));
    if (word == 0) continue;
    for (std::size_t k = i; k < std::min(i + 8, n); ++k)
      if (flags[k]) h.add(k);
  }
  return h.value();
}

}  // namespace magellan::controller::recognition
