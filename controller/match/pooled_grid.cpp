// Max-pooled bit planes of a stored grid (docs/recognition.md).
#include "controller/match/pooled_grid.hpp"

#include <algorithm>
#include <stdexcept>

namespace magellan::controller::match {
namespace {

// dst = src shifted towards higher bit indices by s (0 < s < 64) over n words.
void shift_up(const std::uint64_t* src, std::uint64_t* dst, int n, int s) {
  for (int i = n - 1; i >= 0; --i) dst[i] = (src[i] << s) | (i > 0 ? src[i - 1] >> (64 - s) : 0);
}

void mask_tail(std::uint64_t* row, int n, int width) {
  const int used = width - 64 * (n - 1);  // bits used in the last word, 1..64
  if (used < 64) row[n - 1] &= (std::uint64_t{1} << used) - 1;
}

}  // namespace

void check(const PooledGridOptions& o, const base::OptionCheck& c) {
  c.range("max_block_cells", o.max_block_cells, 1, 63);
}

// Block sizes from 1 up to `top`, each level at most twice the one below.
static std::vector<int> block_sizes(int top) {
  std::vector<int> down{top};
  while (down.back() > 1) down.push_back((down.back() + 1) / 2);
  return {down.rbegin(), down.rend()};
}

PooledGrid::PooledGrid(const PooledGridOptions& options, int grid_width, int grid_height)
    : options_(options), width_(grid_width), height_(grid_height) {
  base::validate(options_, "pooled grid option");
  if (width_ < 2 || height_ < 2 || width_ % 2 || height_ % 2 || width_ > 4096 || height_ > 4096)
    throw std::invalid_argument("pooled grids need even grid sizes in [2, 4096]");
  blocks_ = block_sizes(options_.max_block_cells);
  levels_ = static_cast<int>(blocks_.size()) - 1;
  std::size_t total = 0;
  for (int h = 0; h <= levels_; ++h) {
    offsets_.push_back(total);
    total += static_cast<std::size_t>(level_height(h)) * 3 * words(h);
  }
  planes_.assign(total, 0);
  scratch_.assign(static_cast<std::size_t>(7) * words(levels_), 0);
}

int PooledGrid::level_of_block(int b) const {
  for (int h = 0; h <= levels_; ++h)
    if (blocks_[h] == b) return h;
  return -1;
}

bool PooledGrid::prepare(const grid::EvidenceGrid& stored) {
  stored_ = nullptr;
  if (stored.width() != width_ || stored.height() != height_) return false;
  std::fill(planes_.begin(), planes_.end(), 0);
  unknown_count_ = 0;
  const int n = words(0);
  for (int y = 0; y < height_; ++y) {
    std::uint64_t* r = mutable_row(0, y);
    for (int x = 0; x < width_; ++x) {
      const grid::CellState s = stored.state(x, y);
      const int plane = s == grid::CellState::kOccupied ? 0 : s == grid::CellState::kFree ? 1 : 2;
      r[plane * n + (x >> 6)] |= std::uint64_t{1} << (x & 63);
      unknown_count_ += plane == 2 ? 1 : 0;
    }
  }
  for (int h = 1; h <= levels_; ++h) pool_level(h);
  stored_ = &stored;
  return true;
}

// Level h from level h - 1 with s = b(h) - b(h-1) <= b(h-1): the block [0, b(h)) is the union of
// [0, b(h-1)) and [s, s + b(h-1)), so L_h[i] = op(L_{h-1}[i - s], L_{h-1}[i]) in x, then in y,
// with positions outside level h - 1 reading as 0 (op = OR for A and B, AND for C).
void PooledGrid::pool_level(int h) {
  const int s = blocks_[h] - blocks_[h - 1];
  const int pn = words(h - 1), n = words(h);
  const int prev_rows = level_height(h - 1);
  const int width = level_width(h);
  std::uint64_t* src = scratch_.data() + 6 * n;     // one plane of level h-1, widened to n words
  auto pooled_x = [&](int q, std::uint64_t* out) {  // x-pooled row q of level h-1, 3 planes
    std::fill(out, out + 3 * n, 0);
    if (q < 0 || q >= prev_rows) return;
    const std::uint64_t* in = row(h - 1, q);
    for (int p = 0; p < 3; ++p) {
      std::fill(src, src + n, 0);
      std::copy(in + p * pn, in + (p + 1) * pn, src);
      std::uint64_t* o = out + p * n;
      shift_up(src, o, n, s);
      for (int i = 0; i < n; ++i) o[i] = p < 2 ? (o[i] | src[i]) : (o[i] & src[i]);
      mask_tail(o, n, width);
    }
  };
  std::uint64_t* a = scratch_.data();
  std::uint64_t* b = a + 3 * n;
  for (int q = 0; q < level_height(h); ++q) {
    pooled_x(q, a);
    pooled_x(q - s, b);
    std::uint64_t* out = mutable_row(h, q);
    for (int i = 0; i < 2 * n; ++i) out[i] = a[i] | b[i];
    for (int i = 2 * n; i < 3 * n; ++i) out[i] = a[i] & b[i];
  }
}

}  // namespace magellan::controller::match
