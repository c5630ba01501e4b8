// Rotated bit-plane copies of a recognition grid (docs/recognition.md).
#include "controller/match/rotated_grid_set.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <stdexcept>

#include "controller/match/cell_mapping.hpp"

namespace magellan::controller::match {

void check(const RotatedGridSetOptions& o, const base::OptionCheck& c) {
  c.range("angle_count", o.angle_count, 1, 36000);
}

RotatedGridSet::RotatedGridSet(const RotatedGridSetOptions& options, int grid_width,
                               int grid_height)
    : options_(options), width_(grid_width), height_(grid_height) {
  base::validate(options_, "rotated grid option");
  if (width_ < 2 || height_ < 2 || width_ % 2 || height_ % 2 || width_ > 4096 || height_ > 4096)
    throw std::invalid_argument("rotated grids need even grid sizes in [2, 4096]");
  // Holds the grid at any rotation with a cell to spare; even, so that offsets between the
  // span and an even-sized stored grid are whole cells.
  const double diagonal = std::sqrt(double(width_) * width_ + double(height_) * height_);
  span_ = static_cast<int>(std::ceil(diagonal)) + 2;
  span_ += span_ % 2;
  words_ = (span_ + 63) / 64 + 2;
  planes_.assign(static_cast<std::size_t>(options_.angle_count) * span_ * 2 * words_, 0);
  extents_.assign(options_.angle_count, Extent{});
  states_.assign(static_cast<std::size_t>(width_) * height_, 0);
}

double RotatedGridSet::angle(int k) const {
  const int n = options_.angle_count;
  const int signed_k = 2 * k < n ? k : k - n;
  return signed_k * (hal::kTwoPi / n);
}

int RotatedGridSet::nearest_index(double theta) const {
  const int n = options_.angle_count;
  const double steps = hal::wrap_angle_positive(theta) / (hal::kTwoPi / n);
  return static_cast<int>(std::lround(steps)) % n;
}

AngleWindow RotatedGridSet::window_around(double centre, double half_width) const {
  const int n = options_.angle_count;
  const double step = hal::kTwoPi / n;
  const double lo = std::ceil((centre - half_width) / step - 1e-9);
  const double hi = std::floor((centre + half_width) / step + 1e-9);
  if (!(hi >= lo)) return {nearest_index(centre), 1};
  const int count = static_cast<int>(std::min<double>(n, hi - lo + 1.0));
  const int first = static_cast<int>(((static_cast<long long>(lo) % n) + n) % n);
  return {first, count};
}

bool RotatedGridSet::start(const grid::EvidenceGrid& rec, const AngleWindow& window) {
  status_ = SearchStatus::kIdle;
  rec_ = nullptr;
  if (rec.width() != width_ || rec.height() != height_) return false;
  if (window.count < 1 || window.count > options_.angle_count || window.first < 0 ||
      window.first >= options_.angle_count)
    return false;
  window_ = window;
  rec_ = &rec;
  content_x0_ = width_, content_x1_ = -1, content_y0_ = height_, content_y1_ = -1;
  for (int y = 0; y < height_; ++y) {
    for (int x = 0; x < width_; ++x) {
      const grid::CellState s = rec.state(x, y);
      states_[y * width_ + x] = s == grid::CellState::kOccupied ? 1 : s == grid::CellState::kFree ? 2 : 0;
      if (s == grid::CellState::kUnknown) continue;
      content_x0_ = std::min(content_x0_, x), content_x1_ = std::max(content_x1_, x);
      content_y0_ = std::min(content_y0_, y), content_y1_ = std::max(content_y1_, y);
    }
  }
  next_ = 0;
  status_ = SearchStatus::kRunning;
  return true;
}

SearchStatus RotatedGridSet::step(std::int64_t budget) {
  if (status_ != SearchStatus::kRunning) return status_;
  for (std::int64_t used = 0; used < budget && next_ < window_.count; ++used)
    rotate(window_angle(next_++));
  if (next_ == window_.count) status_ = SearchStatus::kDone;
  return status_;
}

bool RotatedGridSet::prepare(const grid::EvidenceGrid& rec) {
  if (!start(rec)) return false;
  step(window_.count);
  return true;
}

namespace {

// D cells [x0, x1] x [y0, y1] (inclusive).
struct CellRange {
  int x0, x1, y0, y1;
};

// Bounding box in D of the content box [cx[0], cx[1]] x [cy[0], cy[1]] (cells, relative to
// the grid centre) rotated by rot, with a cell and a half to spare for rounding; every D cell
// outside it maps outside the content box.
CellRange rotated_bounds(const Rotation& rot, const double (&cx)[2], const double (&cy)[2],
                         int span) {
  double lox = 1e300, hix = -1e300, loy = 1e300, hiy = -1e300;
  for (const double px : cx) {
    for (const double py : cy) {
      const double qx = rot.c * px - rot.s * py, qy = rot.s * px + rot.c * py;
      lox = std::min(lox, qx), hix = std::max(hix, qx);
      loy = std::min(loy, qy), hiy = std::max(hiy, qy);
    }
  }
  const double half = 0.5 * span;
  return {std::max(0, static_cast<int>(std::floor(lox + half - 1.5))),
          std::min(span - 1, static_cast<int>(std::floor(hix + half + 1.5))),
          std::max(0, static_cast<int>(std::floor(loy + half - 1.5))),
          std::min(span - 1, static_cast<int>(std::floor(hiy + half + 1.5)))};
}

struct Interval {
  double lo, hi;  // empty when lo > hi
};

// The u interval of the D row at v whose sources R^-1 (u, v) fall in the content box (a line
// through a box).
Interval source_interval(const Rotation& rot, double v, const double (&cx)[2],
                         const double (&cy)[2]) {
  double ulo = -1e300, uhi = 1e300;
  auto clip = [&](double a, double b, double lo, double hi) {  // a u + b in [lo, hi]
    if (std::abs(a) < 1e-9) {
      if (b < lo - 1.0 || b > hi + 1.0) ulo = 1e300;
      return;
    }
    const double p = (lo - b) / a, q = (hi - b) / a;
    ulo = std::max(ulo, std::min(p, q)), uhi = std::min(uhi, std::max(p, q));
  };
  clip(rot.c, rot.s * v, cx[0], cx[1]);
  clip(-rot.s, rot.c * v, cy[0], cy[1]);
  return {ulo, uhi};
}

// Grows e by the cells of D row my that are not unknown, from the row's words [w0, w1].
void extend_extent(const std::uint64_t* occ, const std::uint64_t* fre, int w0, int w1, int my,
                   RotatedGridSet::Extent& e) {
  for (int w = w0; w <= w1; ++w) {
    const std::uint64_t any = occ[w] | fre[w];
    if (any == 0) continue;
    const int first = 64 * w + std::countr_zero(any) - 64;
    const int last = 64 * w + 63 - std::countl_zero(any) - 64;
    if (e.empty) e = RotatedGridSet::Extent{false, my, my, first, last};
    e.row_hi = my;
    e.col_lo = std::min(e.col_lo, first), e.col_hi = std::max(e.col_hi, last);
  }
}

}  // namespace

int RotatedGridSet::resample_row(const Rotation& rot, int my, int row_x0, int row_x1,
                                 std::uint64_t* occ, std::uint64_t* fre) const {
  // source_cell() stepped in integers: in units of 2^-(kRotationBits + 1) cells,
  // X = c (2u) + s (2v) + w 2^kRotationBits and Y = c (2v) - s (2u) + h 2^kRotationBits,
  // exact, so floor(X) is X >> (kRotationBits + 1) just as the double lookup rounds it.
  const std::int64_t u2 = 2 * row_x0 + 1 - span_;
  const std::int64_t v2 = 2 * my + 1 - span_;
  std::int64_t xi = rot.ci * u2 + rot.si * v2 + (std::int64_t{width_} << kRotationBits);
  std::int64_t yi = rot.ci * v2 - rot.si * u2 + (std::int64_t{height_} << kRotationBits);
  const std::int64_t dxi = 2 * rot.ci, dyi = -2 * rot.si;
  // Branch-free per cell: a word of each plane is gathered in registers and stored when
  // the row moves to the next word.
  int word = (64 + row_x0) >> 6;
  std::uint64_t ow = 0, fw = 0;
  for (int mx = row_x0; mx <= row_x1; ++mx, xi += dxi, yi += dyi) {
    const int bit = 64 + mx;
    if ((bit >> 6) != word) {
      occ[word] |= ow, fre[word] |= fw;
      ow = fw = 0, word = bit >> 6;
    }
    const std::int64_t sx = xi >> (kRotationBits + 1), sy = yi >> (kRotationBits + 1);
    const bool inside = sx >= 0 && sy >= 0 && sx < width_ && sy < height_;
    const std::uint64_t code = states_[inside ? sy * width_ + sx : 0] & (inside ? 3u : 0u);
    ow |= (code & 1u) << (bit & 63);
    fw |= (code >> 1) << (bit & 63);
  }
  occ[word] |= ow, fre[word] |= fw;
  return word;
}

void RotatedGridSet::rotate(int k) {
  std::uint64_t* base = planes_.data() + static_cast<std::size_t>(k) * span_ * 2 * words_;
  std::fill(base, base + static_cast<std::size_t>(span_) * 2 * words_, 0);
  Extent e;
  if (content_x1_ >= content_x0_) {
    const Rotation rot(angle(k));
    const double cx[2] = {content_x0_ - 0.5 * width_, content_x1_ + 1 - 0.5 * width_};
    const double cy[2] = {content_y0_ - 0.5 * height_, content_y1_ + 1 - 0.5 * height_};
    const CellRange box = rotated_bounds(rot, cx, cy, span_);
    const double half = 0.5 * span_;
    for (int my = box.y0; my <= box.y1; ++my) {
      const double v = my + 0.5 - 0.5 * span_;
      const Interval u = source_interval(rot, v, cx, cy);
      if (u.lo > u.hi) continue;
      // The row's cells whose sources fall in the content box, widened by two cells for
      // rounding.
      const int row_x0 = std::max(box.x0, static_cast<int>(std::floor(u.lo + half - 0.5)) - 2);
      const int row_x1 = std::min(box.x1, static_cast<int>(std::ceil(u.hi + half - 0.5)) + 2);
      std::uint64_t* occ = base + static_cast<std::size_t>(my) * 2 * words_;
      std::uint64_t* fre = occ + words_;
      const int last_word = resample_row(rot, my, row_x0, row_x1, occ, fre);
      extend_extent(occ, fre, (64 + row_x0) >> 6, last_word, my, e);
    }
  }
  extents_[k] = e;
}

}  // namespace magellan::controller::match
