// Reference match score (paper 2.3 and 2.4): the straightforward per-cell definition of
// match_types.hpp, for arbitrary real-valued transforms. The fast matcher is tested against it,
// and the paper's hill climb refines with it.
#pragma once

#include "controller/grid/evidence_grid.hpp"
#include "controller/match/match_types.hpp"

namespace magellan::controller::match {

// score(T) summed over every cell of `stored`; `t` in cells of `stored` (which must share the
// resolution of `rec`; sizes may differ).
int reference_score(const grid::EvidenceGrid& rec, const grid::EvidenceGrid& stored,
                    const CellTransform& t, Metric metric);

// The per-cell metric s(i, j).
inline int cell_score(grid::CellState rec, grid::CellState stored, Metric metric) {
  if (rec != stored) return 0;
  return metric == Metric::kThreeState || rec != grid::CellState::kUnknown ? 1 : 0;
}

}  // namespace magellan::controller::match
