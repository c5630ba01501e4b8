// Map adaptation, beyond paper 2.4: after a good registration the mature short-term grid is
// fused into the room grid with a bounded weight. Every pass moves a room cell only a
// fraction of the way towards what the short-term grid saw, so a change that persists over
// several passes (moved furniture) enters the map, while a person walking by -- seen in one
// pass and gone in the next -- washes out again.
#pragma once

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
};

const char* validate(const MapAdaptationOptions& options);

// Fuses `short_term` into `room` under t (the registration's transform: short-term frame into
// room cells, rad), through the same cell mapping as matching. Returns the cells changed.
// Performs no allocation.
int adapt_room_grid(grid::EvidenceGrid& room, const grid::EvidenceGrid& short_term,
                    const match::CellTransform& t, const MapAdaptationOptions& options);

}  // namespace magellan::controller::localization
