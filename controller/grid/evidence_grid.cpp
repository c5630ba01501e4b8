// Evidence grid storage (paper 2.2.1).
#include "controller/grid/evidence_grid.hpp"

#include <algorithm>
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
}

std::optional<Cell> EvidenceGrid::world_to_cell(hal::Vec2 p) const {
  const hal::Vec2 c = to_cell_coordinates(p);
  if (!(c.x >= 0.0 && c.y >= 0.0)) return std::nullopt;  // also rejects NaN
  if (c.x >= options_.width || c.y >= options_.height) return std::nullopt;
  return Cell{static_cast<int>(c.x), static_cast<int>(c.y)};
}

void EvidenceGrid::clear() {
  std::fill(cells_.begin(), cells_.end(), static_cast<std::int16_t>(options_.prior_log_odds));
  hash_stale_ = true;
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
  hash_stale_ = true;
  return true;
}

int EvidenceGrid::count(CellState s) const {
  int n = 0;
  for (const std::int16_t c : cells_) n += state_of(c) == s ? 1 : 0;
  return n;
}

namespace {

// The cells 8 bytes at a time in the four lanes of hal::WordHash (a byte at a time is a
// multiply per byte, and the short-term grids change every tick), whole groups of four words
// only; the lanes, the rest of the bytes and the count folded into h.
void add_cells(hal::Fnv1a& h, const std::vector<std::int16_t>& cells) {
  hal::WordHash w;
  const std::size_t bytes = cells.size() * sizeof(std::int16_t);
  const std::size_t grouped = bytes / 32 * 32;
  w.add_words(cells.data(), grouped);
  for (const std::uint64_t l : w.lanes()) h.add(l);
  h.add_bytes(reinterpret_cast<const unsigned char*>(cells.data()) + grouped, bytes - grouped);
  h.add(bytes);
}

}  // namespace

std::uint64_t EvidenceGrid::state_hash() const {
  if (!hash_stale_) return hash_;
  hal::Fnv1a h;
  h.add(options_.width);
  h.add(options_.height);
  h.add(options_.resolution_m);
  h.add(options_.prior_log_odds);
  h.add(options_.min_log_odds);
  h.add(options_.max_log_odds);
  add_cells(h, cells_);
  hash_ = h.value();
  hash_stale_ = false;
  return hash_;
}

}  // namespace magellan::controller::grid
