// Bit-plane match scores (docs/recognition.md).
#include "controller/match/fast_score.hpp"

#include <algorithm>
#include <bit>

namespace magellan::controller::match {
namespace {

int floor_div64(int a) { return a >= 0 ? a / 64 : -((-a + 63) / 64); }

template <bool kThreeState>
int sum_planes(const RotatedGridSet& rec, int k, const PooledGrid& st, int level, int tx, int ty) {
  const RotatedGridSet::Extent& e = rec.extent(k);
  if (e.empty) return 0;
  const int origin = st.origin(level);
  // Stored-side index q and span index m are related by m = q + d (per axis).
  const int dx = (rec.span() - st.grid_width()) / 2 - origin - tx;
  const int dy = (rec.span() - st.grid_height()) / 2 - origin - ty;
  const int q0 = std::max(0, e.row_lo - dy);
  const int q1 = std::min(st.level_height(level) - 1, e.row_hi - dy);
  const int n = st.words(level);
  const int w0 = std::max(0, floor_div64(e.col_lo - dx));
  const int w1 = std::min(n - 1, floor_div64(e.col_hi - dx));
  if (q0 > q1 || w0 > w1) return 0;
  // Stored word w holds span bits [64 w + d, 64 w + d + 63], at padded bit 64 w + d + 64 of a
  // span row. That window overlaps the content, so it starts at bit >= 1 and its last word
  // index stays inside the padded row: no bounds checks below.
  const int bit0 = 64 * w0 + dx + 64;
  const int i0 = bit0 >> 6;
  const int sh = bit0 & 63;
  const int rw = rec.words_per_row();
  int plus = 0, minus = 0;
  for (int q = q0; q <= q1; ++q) {
    const std::uint64_t* ro = rec.row(k, q + dy) + i0;
    const std::uint64_t* rf = ro + rw;
    const std::uint64_t* sa = st.row(level, q);
    const std::uint64_t* sb = sa + n;
    const std::uint64_t* sc = sb + n;
    for (int w = w0, i = 0; w <= w1; ++w, ++i) {
      const std::uint64_t o = (ro[i] >> sh) | ((ro[i + 1] << (63 - sh)) << 1);
      const std::uint64_t f = (rf[i] >> sh) | ((rf[i + 1] << (63 - sh)) << 1);
      plus += std::popcount(o & sa[w]) + std::popcount(f & sb[w]);
      if constexpr (kThreeState) minus += std::popcount((o | f) & sc[w]);
    }
  }
  return plus - minus;
}

}  // namespace

bool compatible(const RotatedGridSet& rec, const PooledGrid& stored) {
  return rec.ready() && stored.ready() && rec.grid() != nullptr && stored.grid() != nullptr &&
         (rec.span() - stored.grid_width()) % 2 == 0 &&
         (rec.span() - stored.grid_height()) % 2 == 0 &&
         rec.grid()->resolution() == stored.grid()->resolution();
}

int fast_score(const RotatedGridSet& rec, int angle_index, const PooledGrid& stored, int level,
               int tx, int ty, Metric metric) {
  if (metric == Metric::kThreeState)
    return stored.unknown_count() + sum_planes<true>(rec, angle_index, stored, level, tx, ty);
  return sum_planes<false>(rec, angle_index, stored, level, tx, ty);
}

}  // namespace magellan::controller::match
