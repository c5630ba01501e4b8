// Map adaptation, beyond paper 2.4: after a good registration the mature short-term grid is
// fused into the room grid with a bounded weight. Every pass moves a room cell only a
// fraction of the way towards what the short-term grid saw, so a change that persists over
// several passes (moved furniture) enters the map, while a person walking by -- seen in one
// pass and gone in the next -- washes out again.
#pragma once

#include <cstdint>
#include <vector>

#include "controller/base/option_check.hpp"
#include "controller/grid/evidence_grid.hpp"
#include "controller/match/match_types.hpp"

namespace magellan::controller::localization {

struct MapAdaptationOptions {
  // Fraction of the difference (short-term minus room log-odds) a pass applies to a cell.
  double weight = 0.25;
  // Largest change of one cell in one pass, log-odds units (100 per nat).
  int max_step = 60;
  // Short-term cells nearer the prior than this carry too little evidence to adapt on.
  int min_evidence = 50;
  // Only a registration that confirms the pose adapts the map: a plain (not widened, not at
  // its bounds) match whose correction is at most this large. A larger correction says the
  // pose was off while the short-term grid was built, so the grid is smeared, and fusing it
  // would pull the map after the error.
  double max_correction_m = 0.05;
  double max_correction_rad = 0.0087266;  // 0.5 deg
  // A pass that would change what the map says of a cell (free, occupied or unknown) is a
  // vote; the change is applied only from the persist_passes-th vote on, counting passes
  // whose short-term grids started at least vote_spacing_m of travel apart (the staggered
  // grids overlap, and a person standing still is in all of them). A pass that agrees with
  // the map clears the cell's votes. So a person has to stand in the same spot for several
  // metres of the robot's travel to enter the map, and a moved table enters after five
  // passes (fewer let in the sonar-taught maps' disagreement with the laser's short-term
  // grids on an unchanged layout: docs/localization.md).
  int persist_passes = 5;
  double vote_spacing_m = 2.0;
  // Whether cells the taught map never sensed may become known. Off: adaptation corrects what
  // the map says and never extends it, so on an unchanged layout it has next to nothing to do.
  bool extend_into_unknown = false;
  // A pass changes a cell's state only away from what stays: an occupied room cell is cleared
  // only when the short-term grid has no occupied cell within this many cells of it, and a
  // cell becomes occupied only when the room has none within as many. Nearer, the two grids
  // see the same wall a cell apart -- a wall face on a cell boundary, a registration a
  // fraction of a cell off, grazing laser rays that clear the cell in front of a wall -- and
  // each pass would thin, thicken or move it while nothing in the room moved.
  int edge_cells = 2;
};

// Per-cell votes of one room grid (fixed size; cleared when another room becomes active).
class AdaptationMemory {
 public:
  explicit AdaptationMemory(int cells);
  void clear();
  // Records a vote for cell i by a pass at travelled_m (one per spacing); returns the votes.
  int vote(int i, double travelled_m, double spacing_m);
  void agree(int i) { votes_[static_cast<std::size_t>(i)] = 0; }
  int votes(int i) const { return votes_[static_cast<std::size_t>(i)]; }
  int cells() const { return static_cast<int>(votes_.size()); }

 private:
  std::vector<std::uint8_t> votes_;
  std::vector<float> last_vote_m_;
};

// Limits of every field (base::OptionCheck).
void check(const MapAdaptationOptions& o, const base::OptionCheck& c);

// Fuses `short_term` into `room` under t (the registration's transform: short-term frame into
// room cells, rad), through the same cell mapping as matching. With `memory` (sized for room),
// changes of a cell's state wait for persist_passes votes; travelled_m is the pass's distance
// stamp (when its short-term grid started). Returns the cells changed; *state_changes, when
// given, gets those whose state (free, occupied, unknown) changed. Performs no allocation.
int adapt_room_grid(grid::EvidenceGrid& room, const grid::EvidenceGrid& short_term,
                    const match::CellTransform& t, const MapAdaptationOptions& options,
                    AdaptationMemory* memory = nullptr, double travelled_m = 0.0,
                    int* state_changes = nullptr);

}  // namespace magellan::controller::localization
