// A stored grid as bit planes, with max-pooled levels for branch-and-bound (docs/recognition.md;
// the idea of Cartographer's fast correlative scan matcher, adapted to the three-state
// metric). Level 0 holds the exact planes: A = occupied, B = free, C = unknown. Level h has a
// block size b(h) (1 at level 0, then each level at most twice the one below, up to
// max_block_cells) and holds, for every position p, A = OR and B = OR of the level-0 bits over
// the block p + [0, b(h))^2, and C = AND of the unknown bits over it (cells outside the grid
// count as not unknown). A score at level h and offset t0 is then an upper bound of the exact
// score for every integer offset in t0 + [0, b(h))^2 (match/fast_score.hpp). Block sizes need
// not be powers of two, so the top block can be exactly a search window (11 for +-5 cells).
//
// Layout. Level h covers positions p in [-(b - 1), W) x [-(b - 1), H), i.e. W + b - 1 bits by
// H + b - 1 rows, index q = p + origin(h) with origin(h) = b(h) - 1. Each row is words(h)
// words of A, then of B, then of C; bits past the width are zero.
#pragma once

#include <cstdint>
#include <vector>

#include "controller/base/option_check.hpp"
#include "controller/grid/evidence_grid.hpp"

namespace magellan::controller::match {

struct PooledGridOptions {
  // Block size of the top level, in cells: 2 w + 1 for a global search over +-w cells
  // (GlobalSearch::required_block). Lower levels halve it (rounding up) down to 1.
  int max_block_cells = 11;
};

// Limits of every field (base::OptionCheck).
void check(const PooledGridOptions& o, const base::OptionCheck& c);

class PooledGrid {
 public:
  // Sized for stored grids of grid_width x grid_height cells (both even). Throws
  // std::invalid_argument on invalid options or sizes.
  PooledGrid(const PooledGridOptions& options, int grid_width, int grid_height);

  // Builds every level from `stored` (borrowed: kept for the searches' reference-metric
  // refinement, so it must outlive its use). No allocation. False when the size differs.
  bool prepare(const grid::EvidenceGrid& stored);
  bool ready() const { return stored_ != nullptr; }
  const grid::EvidenceGrid* grid() const { return stored_; }

  int levels() const { return levels_; }  // the top level's index
  int max_block() const { return options_.max_block_cells; }
  // Block size of level h, and the level whose block size is b (-1 if none).
  int block(int h) const { return blocks_[h]; }
  int level_of_block(int b) const;
  int grid_width() const { return width_; }
  int grid_height() const { return height_; }
  int unknown_count() const { return unknown_count_; }
  int origin(int h) const { return blocks_[h] - 1; }
  int level_width(int h) const { return width_ + origin(h); }
  int level_height(int h) const { return height_ + origin(h); }
  int words(int h) const { return (level_width(h) + 63) / 64; }
  // Row q of level h: words(h) words each of A, B and C.
  const std::uint64_t* row(int h, int q) const {
    return planes_.data() + offsets_[h] + static_cast<std::size_t>(q) * 3 * words(h);
  }

 private:
  std::uint64_t* mutable_row(int h, int q) {
    return planes_.data() + offsets_[h] + static_cast<std::size_t>(q) * 3 * words(h);
  }
  void pool_level(int h);

  PooledGridOptions options_;
  std::vector<int> blocks_;
  int levels_ = 0;
  int width_ = 0;
  int height_ = 0;
  int unknown_count_ = 0;
  std::vector<std::size_t> offsets_;
  std::vector<std::uint64_t> planes_;
  std::vector<std::uint64_t> scratch_;  // two x-pooled rows and one plane row
  const grid::EvidenceGrid* stored_ = nullptr;
};

}  // namespace magellan::controller::match
