// Evidence grid (paper 2.2.1; docs/recognition.md): a Cartesian grid of occupancy log-odds
// centred on its own frame origin (the pose where the grid was built). Cells hold log-odds in
// int16 fixed point; an update is one addition plus a clamp (OctoMap-style clamping keeps every
// cell able to change back). Matching (paper 2.3) only looks at three states: above the prior,
// below it, and exactly at it (never sensed, or evidence that cancelled out exactly).
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "controller/base/option_check.hpp"
#include "controller/base/units.hpp"
#include "hal/geometry.hpp"

namespace magellan::controller::grid {

// Fixed-point log-odds: this many units per nat of ln(p / (1 - p)).
inline constexpr double kLogOddsUnitsPerNat = 100.0;

// Conversions for configuration and reports (not for per-cell use).
int log_odds_from_probability(double p);
double probability_from_log_odds(int log_odds);

enum class CellState : std::uint8_t {
  kFree = 0,      // below the prior
  kUnknown = 1,   // exactly at the prior
  kOccupied = 2,  // above the prior
};

struct Cell {
  int x = 0;
  int y = 0;
  constexpr bool operator==(const Cell&) const = default;
};

struct EvidenceGridOptions {
  int width = 128;                      // cells along x; 128 x 128 cover 50 ft x 50 ft
  int height = 128;                     // cells along y
  double resolution_m = base::kPaperCell_m;  // cell side: 50 ft / 128 = 4.6875 in
  // Log-odds of the prior occupancy (0 = p 0.5, which the paper found works well). Cells start
  // here, and "unknown" means exactly this value.
  int prior_log_odds = 0;
  // Clamping bounds (OctoMap's defaults, p 0.12 and p 0.97): a cell never gets so certain that
  // a lasting change in the world cannot flip it back within a few readings.
  int min_log_odds = -200;
  int max_log_odds = 350;
};

// Limits of every field (base::OptionCheck).
void check(const EvidenceGridOptions& o, const base::OptionCheck& c);

class EvidenceGrid {
 public:
  // Allocates width x height cells, all at the prior. Throws std::invalid_argument on options
  // that validate() rejects.
  explicit EvidenceGrid(const EvidenceGridOptions& options = {});

  const EvidenceGridOptions& options() const { return options_; }
  int width() const { return options_.width; }
  int height() const { return options_.height; }
  int cell_count() const { return options_.width * options_.height; }
  double resolution() const { return options_.resolution_m; }
  int prior() const { return options_.prior_log_odds; }

  bool contains(int cx, int cy) const {
    return cx >= 0 && cy >= 0 && cx < options_.width && cy < options_.height;
  }
  int index(int cx, int cy) const { return cy * options_.width + cx; }

  // Cell access; (cx, cy) must be inside the grid.
  int log_odds(int cx, int cy) const { return cells_[index(cx, cy)]; }
  CellState state(int cx, int cy) const { return state_of(cells_[index(cx, cy)]); }
  CellState state_of(int log_odds) const {
    return log_odds > options_.prior_log_odds   ? CellState::kOccupied
           : log_odds < options_.prior_log_odds ? CellState::kFree
                                                : CellState::kUnknown;
  }
  // One evidence update: an addition and a clamp.
  void add(int cx, int cy, int delta) {
    std::int16_t& c = cells_[index(cx, cy)];
    int v = c + delta;
    v = v < options_.min_log_odds ? options_.min_log_odds : v;
    v = v > options_.max_log_odds ? options_.max_log_odds : v;
    c = static_cast<std::int16_t>(v);
    mark(cx, cy);
  }
  // Sets a cell directly (clamped); for building grids in tests and importing stored grids.
  void set_log_odds(int cx, int cy, int value) {
    const int v = value < options_.min_log_odds   ? options_.min_log_odds
                  : value > options_.max_log_odds ? options_.max_log_odds
                                                  : value;
    cells_[index(cx, cy)] = static_cast<std::int16_t>(v);
    mark(cx, cy);
  }
  // Row-major cells, index cy * width + cx.
  const std::int16_t* data() const { return cells_.data(); }

  // Geometry in the grid's own frame: cell (cx, cy) has its centre at
  // ((cx + 0.5 - W/2) * res, (cy + 0.5 - H/2) * res).
  hal::Vec2 cell_centre(int cx, int cy) const {
    return {(cx + 0.5 - 0.5 * options_.width) * options_.resolution_m,
            (cy + 0.5 - 0.5 * options_.height) * options_.resolution_m};
  }
  // The cell containing a point of the grid frame, or nothing outside the grid.
  std::optional<Cell> world_to_cell(hal::Vec2 p) const;
  // Same in continuous cell coordinates (cell (cx, cy) spans [cx, cx + 1) x [cy, cy + 1)).
  hal::Vec2 to_cell_coordinates(hal::Vec2 p) const {
    return {p.x / options_.resolution_m + 0.5 * options_.width,
            p.y / options_.resolution_m + 0.5 * options_.height};
  }

  // Every cell back to the prior.
  void clear();
  // Copies another grid's cells without allocating; false (and nothing copied) when the two
  // grids differ in size, resolution, prior or clamps.
  bool copy_from(const EvidenceGrid& other);
  bool same_geometry(const EvidenceGrid& other) const;

  int count(CellState s) const;
  // A hash of geometry and cells, for state hashes that logs and tests compare. A replay
  // recorder hashes the controller every tick: the grid keeps a hash per tile of kTile x kTile
  // cells and a bit per tile that a change sets, and hashes again only the tiles changed since
  // (a short-term grid being fused changes a few tiles a tick; rooms and places seldom change).
  std::uint64_t state_hash() const;
  static constexpr int kTileShift = 4;
  static constexpr int kTile = 1 << kTileShift;  // tile side in cells

 private:
  void mark(int cx, int cy) {
    const int t = (cy >> kTileShift) * tiles_x_ + (cx >> kTileShift);
    dirty_[static_cast<std::size_t>(t) >> 6] |= std::uint64_t{1} << (t & 63);
    hash_stale_ = true;
  }
  void mark_all();
  std::uint64_t tile_hash(int tile) const;

  EvidenceGridOptions options_;
  std::vector<std::int16_t> cells_;
  int tiles_x_ = 0;  // tiles along x (the edge ones may be narrower)
  mutable std::vector<std::uint64_t> tile_hash_;  // a hash per tile, row-major
  mutable std::vector<std::uint64_t> dirty_;      // a bit per tile changed since its hash
  mutable std::uint64_t hash_ = 0;
  mutable bool hash_stale_ = true;
};

}  // namespace magellan::controller::grid
