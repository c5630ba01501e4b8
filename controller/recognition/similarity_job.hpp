// Look-alike places, known at teaching time: every place grid is matched against every other
// over 360 deg -- as a recognition grid swept at the first place would be -- and the map keeps
// each place's most alike others (map::Similarity). Recognition then asks for a larger lead
// between places that are alike than between places that have nothing in common.
//
// A bounded job like recognition: after a place is taught (or loaded without its
// comparisons), the pairs involving it are stale; step() spends at most a budget of work
// units (rotated copies, match evaluations) and finishes one place's row at a time. The
// result does not depend on the slicing.
#pragma once

#include <cstdint>

#include "controller/base/fixed_vector.hpp"
#include "controller/base/ids.hpp"
#include "controller/map/world_map.hpp"
#include "controller/match/global_search.hpp"
#include "controller/match/rotated_grid_set.hpp"

namespace magellan::controller::recognition {

class SimilarityJob {
 public:
  // Sized for max_places places of grid_width x grid_height cells; the search is
  // recognition's (its window and angles).
  SimilarityJob(const match::RotatedGridSetOptions& rotations, const match::GlobalSearchOptions& search,
                int max_places, int grid_width, int grid_height);
  SimilarityJob(const SimilarityJob&) = delete;
  SimilarityJob& operator=(const SimilarityJob&) = delete;

  // Place p was taught or its grid changed (of place_count places): every comparison with it
  // is stale. A job in progress on p's row starts that row again.
  void place_changed(base::PlaceId p, int place_count);
  // Every comparison of the map's places whose list is not complete is stale (after loading).
  void stale_where_incomplete(const map::WorldMap& map);
  bool pending() const { return pending_ > 0; }

  // Spends at most `budget` work units. Returns the place whose row it completed (its
  // similarity list in `map` is then complete), else an invalid id.
  base::PlaceId step(map::WorldMap& map, std::int64_t budget);
  std::uint64_t state_hash() const;

 private:
  bool stale(int a, int b) const { return stale_[static_cast<std::size_t>(a * max_places_ + b)] != 0; }
  void set_stale(int a, int b, bool v);
  bool row_has_stale(int a, int place_count) const;
  // Writes the finished search's result into row_'s list.
  void record(map::WorldMap& map);

  int max_places_;
  base::FixedVector<std::uint8_t> stale_;  // [a * max_places + b]: a's grid against b's
  int pending_ = 0;                        // stale pairs
  match::RotatedGridSet rotated_;
  match::GlobalSearch search_;
  int row_ = -1;         // place whose grid is rotated (-1: none)
  int col_ = -1;         // place searched against (-1: rotating or between pairs)
  bool rotating_ = false;
};

}  // namespace magellan::controller::recognition
