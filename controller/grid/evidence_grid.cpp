// Evidence grid storage (paper 2.2.1).
#include "controller/grid/evidence_grid.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "hal/rng.hpp"
#include "hal/word_hash.hpp"

namespace magellan::controller::grid {

int log_odds_from_probability(double p) {
  p = std::clamp(p, 1e-6, 1.0 - 1e-6);
  return static_cast<int>(std::lround(std::log(p / (1.0 - p)) * kLogOddsUnitsPerNat));
}

double probability_from_log_odds(int log_odds) {
  return 1.0 / (1.0 + std::exp(-static_cast<double>(log_odds) / kLogOddsUnitsPerNat));
}

void check(const EvidenceGridOptions& o, const base::OptionCheck& c) {
  constexpr int kMaxSide = 4096;  // keeps cell indices and scores far inside int
  c.range("width", o.width, 2, kMaxSide);
  c.range("height", o.height, 2, kMaxSide);
  c.range("resolution_m", o.resolution_m, 1e-6, 1e3);
  constexpr int lo = std::numeric_limits<std::int16_t>::min();
  constexpr int hi = std::numeric_limits<std::int16_t>::max();
  c.range("min_log_odds", o.min_log_odds, lo, o.prior_log_odds - 1);
  c.range("max_log_odds", o.max_log_odds, o.prior_log_odds + 1, hi);
}

EvidenceGrid::EvidenceGrid(const EvidenceGridOptions& options) : options_(options) {
  base::validate(options_, "grid option");
  cells_.assign(static_cast<std::size_t>(options_.width) * options_.height,
                static_cast<std::int16_t>(options_.prior_log_odds));
  tiles_x_ = (options_.width + kTile - 1) >> kTileShift;
  const int tiles_y = (options_.height + kTile - 1) >> kTileShift;
  const std::size_t tiles = static_cast<std::size_t>(tiles_x_) * tiles_y;
  tile_hash_.assign(tiles, 0);
  dirty_.assign((tiles + 63) / 64, 0);
  mark_all();
}

void EvidenceGrid::mark_all() {
  const std::size_t tiles = tile_hash_.size();
  std::fill(dirty_.begin(), dirty_.end(), ~std::uint64_t{0});
  if (tiles % 64 != 0) dirty_.back() = (std::uint64_t{1} << (tiles % 64)) - 1;
  hash_stale_ = true;
}

std::optional<Cell> EvidenceGrid::world_to_cell(hal::Vec2 p) const {
  const hal::Vec2 c = to_cell_coordinates(p);
  if (!(c.x >= 0.0 && c.y >= 0.0)) return std::nullopt;  // also rejects NaN
  if (c.x >= options_.width || c.y >= options_.height) return std::nullopt;
  return Cell{static_cast<int>(c.x), static_cast<int>(c.y)};
}

void EvidenceGrid::clear() {
  std::fill(cells_.begin(), cells_.end(), static_cast<std::int16_t>(options_.prior_log_odds));
  mark_all();
}

bool EvidenceGrid::same_geometry(const EvidenceGrid& o) const {
  return options_.width == o.options_.width && options_.height == o.options_.height &&
         options_.resolution_m == o.options_.resolution_m &&
         options_.prior_log_odds == o.options_.prior_log_odds &&
         options_.min_log_odds == o.options_.min_log_odds &&
         options_.max_log_odds == o.options_.max_log_odds;
}

bool EvidenceGrid::copy_from(const EvidenceGrid& other) {
  if (!same_geometry(other)) return false;
  std::copy(other.cells_.begin(), other.cells_.end(), cells_.begin());
  mark_all();
  return true;
}

int EvidenceGrid::count(CellState s) const {
  int n = 0;
  for (const std::int16_t c : cells_) n += state_of(c) == s ? 1 : 0;
  return n;
}

// One tile's cells a row at a time, 8 bytes a step in the lanes of hal::WordHash (a byte at a
// time is a multiply per byte); the tiles at the right and top edges may be narrower.
std::uint64_t EvidenceGrid::tile_hash(int tile) const {
  const int tx = tile % tiles_x_;
  const int ty = tile / tiles_x_;
  const int x0 = tx << kTileShift;
  const int y0 = ty << kTileShift;
  const int w = std::min(kTile, options_.width - x0);
  const int h = std::min(kTile, options_.height - y0);
  hal::WordHash hash;
  for (int y = y0; y < y0 + h; ++y) {
    hash.add_words(cells_.data() + index(x0, y), static_cast<std::size_t>(w) * sizeof(std::int16_t));
  }
  return hash.value();
}

std::uint64_t EvidenceGrid::state_hash() const {
  if (!hash_stale_) return hash_;
  for (std::size_t word = 0; word < dirty_.size(); ++word) {
    for (std::uint64_t bits = dirty_[word]; bits != 0; bits &= bits - 1) {
      const int tile = static_cast<int>(word * 64) + std::countr_zero(bits);
      tile_hash_[static_cast<std::size_t>(tile)] = tile_hash(tile);
    }
    dirty_[word] = 0;
  }
  hal::Fnv1a h;
  h.add(options_.width);
  h.add(options_.height);
  h.add(options_.resolution_m);
  h.add(options_.prior_log_odds);
  h.add(options_.min_log_odds);
  h.add(options_.max_log_odds);
  hal::WordHash tiles;
  tiles.add_words(tile_hash_.data(), tile_hash_.size() * sizeof(std::uint64_t));
  h.add(tiles.value());
  hash_ = h.value();
  hash_stale_ = false;
  return hash_;
}

}  // namespace magellan::controller::grid
