// Rotated copies of a recognition grid as bit planes (docs/recognition.md): one copy per angle
// of a fixed set covering 360 deg, so that a score at any of those angles and any integer-cell
// translation is AND / popcount over shifted rows (match/fast_score.hpp). The copies are
// resampled with the same cell lookup as the reference (match/cell_mapping.hpp).
//
// Layout. Copy k lives on a square "span" domain D of S x S cells centred on the recognition
// grid's origin, large enough to hold the grid rotated by any angle (S >= its diagonal + 2).
// D cell m holds the state of the recognition cell containing R(angle(k))^-1 c_m. Each D row
// is stored as words_per_row() 64-bit words: one zero word, S bits (bit x of the row is word
// 1 + x / 64, bit x % 64), then zero words; planes "occupied" and "free" alternate per row.
#pragma once

#include <cstdint>
#include <vector>

#include "controller/base/option_check.hpp"
#include "controller/grid/evidence_grid.hpp"
#include "controller/match/match_types.hpp"

namespace magellan::controller::match {

struct Rotation;  // match/cell_mapping.hpp

struct RotatedGridSetOptions {
  // Number of angles over 360 deg: angle(k) = k * 360 / angle_count (wrapped to [-180, 180)).
  // 360 gives 1 deg steps; the hill-climb refinement goes below that.
  int angle_count = 360;
};

// Limits of every field (base::OptionCheck).
void check(const RotatedGridSetOptions& o, const base::OptionCheck& c);

// A run of consecutive angle indices, first, first + 1, ... (mod angle_count), count of them.
struct AngleWindow {
  int first = 0;
  int count = 0;
};

class RotatedGridSet {
 public:
  // Sized for recognition grids of grid_width x grid_height cells (both even, so the grid
  // centre is a cell corner). Throws std::invalid_argument on invalid options or sizes.
  RotatedGridSet(const RotatedGridSetOptions& options, int grid_width, int grid_height);
  RotatedGridSet(const RotatedGridSet&) = delete;
  RotatedGridSet& operator=(const RotatedGridSet&) = delete;

  // Begins building the copies of `rec` (borrowed: it must stay unchanged until the next
  // start). Returns false, and stays idle, when rec's size differs from the one constructed for.
  bool start(const grid::EvidenceGrid& rec) { return start(rec, all_angles()); }
  // Only the copies of `window` (a heading prior): searches then visit only those angles.
  bool start(const grid::EvidenceGrid& rec, const AngleWindow& window);
  // Builds up to `budget` copies (one work unit each). Result does not depend on the slicing.
  SearchStatus step(std::int64_t budget);
  // start() then every step.
  bool prepare(const grid::EvidenceGrid& rec);
  bool ready() const { return status_ == SearchStatus::kDone; }
  const grid::EvidenceGrid* grid() const { return rec_; }

  int angle_count() const { return options_.angle_count; }
  double angle(int k) const;
  // Nearest angle index to theta.
  int nearest_index(double theta) const;
  AngleWindow all_angles() const { return {0, options_.angle_count}; }
  // The angles within half_width of centre (at least the nearest one).
  AngleWindow window_around(double centre, double half_width) const;
  // The angles built by the last start(); the copies of the others are stale.
  const AngleWindow& window() const { return window_; }
  int built() const { return next_; }  // copies of the window built so far
  int window_angle(int i) const { return (window_.first + i) % options_.angle_count; }

  int grid_width() const { return width_; }
  int grid_height() const { return height_; }
  int span() const { return span_; }  // S
  int words_per_row() const { return words_; }
  // Occupied plane of row y of copy k (words_per_row() words); the free plane follows it.
  const std::uint64_t* row(int k, int y) const {
    return planes_.data() + (static_cast<std::size_t>(k) * span_ + y) * 2 * words_;
  }
  // Bounding box (in D cells) of the cells of copy k that are not unknown.
  struct Extent {
    bool empty = true;
    int row_lo = 0, row_hi = -1;
    int col_lo = 0, col_hi = -1;
  };
  const Extent& extent(int k) const { return extents_[k]; }

 private:
  void rotate(int k);
  // Resamples D cells [row_x0, row_x1] of row my of the copy at rot into the row's planes;
  // returns the last word written.
  int resample_row(const Rotation& rot, int my, int row_x0, int row_x1, std::uint64_t* occ,
                   std::uint64_t* fre) const;

  RotatedGridSetOptions options_;
  int width_ = 0;
  int height_ = 0;
  int span_ = 0;
  int words_ = 0;
  std::vector<std::uint64_t> planes_;
  std::vector<Extent> extents_;
  std::vector<std::uint8_t> states_;  // scratch: rec's cells, 1 occupied, 2 free, 0 unknown
  const grid::EvidenceGrid* rec_ = nullptr;
  int content_x0_ = 0, content_x1_ = -1, content_y0_ = 0, content_y1_ = -1;
  AngleWindow window_;
  int next_ = 0;  // copies of the window built
  SearchStatus status_ = SearchStatus::kIdle;
};

}  // namespace magellan::controller::match
