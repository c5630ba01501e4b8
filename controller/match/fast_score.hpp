// Fast match score (docs/recognition.md): the score of match_types.hpp at a precomputed angle
// and an integer-cell translation, by AND / popcount over bit-plane rows. Identical to
// reference_score() at the same transform (tests/controller/match_fast_score_test.cpp).
//
// With o, f the rotated recognition planes (occupied, free) and A, B, C the stored planes:
//   three-state = U + sum popcount(o & A) + popcount(f & B) - popcount((o | f) & C)
//   known-only  =     sum popcount(o & A) + popcount(f & B)
// where U is the number of unknown stored cells: every stored cell scores 1 for "both unknown"
// unless the recognition cell over it is known. On pooled levels the same sums are upper
// bounds over a block of translations (match/pooled_grid.hpp).
#pragma once

#include "controller/match/match_types.hpp"
#include "controller/match/pooled_grid.hpp"
#include "controller/match/rotated_grid_set.hpp"

namespace magellan::controller::match {

// Whether the two can be scored against each other (sizes of matching parity, both ready).
bool compatible(const RotatedGridSet& rec, const PooledGrid& stored);

// Exact score of copy `angle_index` of `rec` translated by (tx, ty) cells against `stored`
// (level 0), or at level h the upper bound of the exact scores over translations
// (tx, ty) + [0, b)^2 with b = stored.block(h). Requires compatible(rec, stored).
int fast_score(const RotatedGridSet& rec, int angle_index, const PooledGrid& stored, int level,
               int tx, int ty, Metric metric);

}  // namespace magellan::controller::match
