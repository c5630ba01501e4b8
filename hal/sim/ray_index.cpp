#include "hal/sim/ray_index.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace magellan::hal::sim {

namespace {
// Buckets are filled conservatively: a segment goes into every cell it passes within this
// distance of, so a ray crossing a cell boundary exactly at a segment still finds it.
constexpr double kBucketSlack = 1e-6;

// True when the segment passes within slack of the axis-aligned square (centre c, half h).
bool segment_touches_cell(const hal::Segment& s, hal::Vec2 c, double h) {
  const hal::Vec2 e = s.b - s.a;
  const double len = e.norm();
  if (len == 0.0) return std::abs(s.a.x - c.x) <= h + kBucketSlack && std::abs(s.a.y - c.y) <= h + kBucketSlack;
  // Separating axis along the segment normal (the two box axes are covered by the bounding
  // box loop of the caller).
  const hal::Vec2 n{-e.y / len, e.x / len};
  const double dist = std::abs(hal::dot(n, c - s.a));
  const double reach = h * (std::abs(n.x) + std::abs(n.y));
  return dist <= reach + kBucketSlack;
}
}  // namespace

RayIndex::RayIndex(const std::vector<hal::Segment>& segments, Options options)
    : segments_(segments) {
  edges_.reserve(segments_.size());
  for (const auto& s : segments_) {
    edges_.push_back({s.a.x, s.a.y, s.b.x - s.a.x, s.b.y - s.a.y});
    const double len = s.length();
    normals_.push_back(len > 0.0 ? hal::Vec2{-(s.b.y - s.a.y) / len, (s.b.x - s.a.x) / len} : hal::Vec2{1.0, 0.0});
  }
  mark_.assign(segments_.size(), 0);
  if (segments_.empty()) return;

  double lx = std::numeric_limits<double>::infinity(), ly = lx, hx = -lx, hy = -lx;
  for (const auto& s : segments_) {
    lx = std::min({lx, s.a.x, s.b.x});
    ly = std::min({ly, s.a.y, s.b.y});
    hx = std::max({hx, s.a.x, s.b.x});
    hy = std::max({hy, s.a.y, s.b.y});
  }
  cell_ = options.cell_m > 0.0 ? options.cell_m : 0.5;
  auto dims = [&](double cell, int& c, int& r) {
    // One cell of margin on every side keeps boundary segments away from the grid edge.
    c = static_cast<int>(std::floor((hx - lx) / cell)) + 3;
    r = static_cast<int>(std::floor((hy - ly) / cell)) + 3;
  };
  dims(cell_, cols_, rows_);
  while (static_cast<std::size_t>(cols_) * static_cast<std::size_t>(rows_) > options.max_cells) {
    cell_ *= 1.5;
    dims(cell_, cols_, rows_);
  }
  inv_cell_ = 1.0 / cell_;
  x0_ = lx - cell_;
  y0_ = ly - cell_;

  // Bucket the segments: (cell, segment) pairs, then a counting sort by cell that keeps the
  // segment order inside each bucket (deterministic).
  std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs;
  const double h = 0.5 * cell_;
  for (std::size_t i = 0; i < segments_.size(); ++i) {
    const auto& s = segments_[i];
    const int c0 = std::max(0, static_cast<int>((std::min(s.a.x, s.b.x) - kBucketSlack - x0_) * inv_cell_));
    const int c1 = std::min(cols_ - 1, static_cast<int>((std::max(s.a.x, s.b.x) + kBucketSlack - x0_) * inv_cell_));
    const int r0 = std::max(0, static_cast<int>((std::min(s.a.y, s.b.y) - kBucketSlack - y0_) * inv_cell_));
    const int r1 = std::min(rows_ - 1, static_cast<int>((std::max(s.a.y, s.b.y) + kBucketSlack - y0_) * inv_cell_));
    for (int r = r0; r <= r1; ++r)
      for (int c = c0; c <= c1; ++c) {
        const hal::Vec2 centre{x0_ + (c + 0.5) * cell_, y0_ + (r + 0.5) * cell_};
        if (segment_touches_cell(s, centre, h))
          pairs.emplace_back(static_cast<std::uint32_t>(r * cols_ + c), static_cast<std::uint32_t>(i));
      }
  }
  const std::size_t ncells = static_cast<std::size_t>(cols_) * static_cast<std::size_t>(rows_);
  cell_start_.assign(ncells + 1, 0);
  for (const auto& p : pairs) ++cell_start_[p.first + 1];
  for (std::size_t c = 0; c < ncells; ++c) cell_start_[c + 1] += cell_start_[c];
  items_.resize(pairs.size());
  std::vector<std::uint32_t> fill(cell_start_.begin(), cell_start_.end() - 1);
  for (const auto& p : pairs) items_[fill[p.first]++] = p.second;
}

std::uint32_t RayIndex::next_epoch() const {
  if (++epoch_ == 0) {
    std::fill(mark_.begin(), mark_.end(), 0u);
    epoch_ = 1;
  }
  return epoch_;
}

// cast()'s helpers are forced inline: as calls they made BM_RayCast (bench/sim_bench.cpp)
// about 10 % slower.
[[gnu::always_inline]] inline bool RayIndex::clip_to_grid(hal::Vec2 o, hal::Vec2 d, double& t0,
                                                         double& t1) const {
  const double x1 = x0_ + cols_ * cell_, y1 = y0_ + rows_ * cell_;
  if (d.x != 0.0) {
    double a = (x0_ - o.x) / d.x, b = (x1 - o.x) / d.x;
    if (a > b) std::swap(a, b);
    t0 = std::max(t0, a);
    t1 = std::min(t1, b);
  } else if (o.x < x0_ || o.x > x1) {
    return false;
  }
  if (d.y != 0.0) {
    double a = (y0_ - o.y) / d.y, b = (y1 - o.y) / d.y;
    if (a > b) std::swap(a, b);
    t0 = std::max(t0, a);
    t1 = std::min(t1, b);
  } else if (o.y < y0_ || o.y > y1) {
    return false;
  }
  return !(t0 > t1);
}

[[gnu::always_inline]] inline void RayIndex::test_bucket(
    std::size_t cell, hal::Vec2 o, hal::Vec2 d, double min_t, std::uint32_t epoch, double& best,
    std::uint32_t& found, std::uint64_t& tests) const {
  const std::uint32_t* items = items_.data();
  const Edge* edges = edges_.data();
  std::uint32_t* mark = mark_.data();
  for (std::uint32_t k = cell_start_[cell], end = cell_start_[cell + 1]; k < end; ++k) {
    const std::uint32_t s = items[k];
    if (mark[s] == epoch) continue;
    mark[s] = epoch;
    ++tests;
    const Edge& g = edges[s];
    const double denom = d.x * g.ey - d.y * g.ex;
    if (std::abs(denom) < 1e-15) continue;  // parallel
    const double inv = 1.0 / denom;
    const double wx = g.ax - o.x, wy = g.ay - o.y;
    const double t = (wx * g.ey - wy * g.ex) * inv;
    if (t <= min_t || t > best) continue;
    const double u = (wx * d.y - wy * d.x) * inv;
    if (u < 0.0 || u > 1.0) continue;
    best = t;
    found = s;
  }
}

bool RayIndex::cast(hal::Vec2 o, hal::Vec2 d, double max_t, hal::RayHit* hit, double min_t) const {
  ++counters_.rays;
  if (cols_ == 0 || !(max_t > min_t)) return false;
  double t0 = std::max(0.0, min_t), t1 = max_t;
  if (!clip_to_grid(o, d, t0, t1)) return false;

  const double px = o.x + d.x * t0, py = o.y + d.y * t0;
  int c = std::clamp(static_cast<int>((px - x0_) * inv_cell_), 0, cols_ - 1);
  int r = std::clamp(static_cast<int>((py - y0_) * inv_cell_), 0, rows_ - 1);
  constexpr double kInf = std::numeric_limits<double>::infinity();
  const int sc = d.x > 0.0 ? 1 : -1, sr = d.y > 0.0 ? 1 : -1;
  double tmx = d.x != 0.0 ? (x0_ + (c + (d.x > 0.0 ? 1 : 0)) * cell_ - o.x) / d.x : kInf;
  double tmy = d.y != 0.0 ? (y0_ + (r + (d.y > 0.0 ? 1 : 0)) * cell_ - o.y) / d.y : kInf;
  const double tdx = d.x != 0.0 ? cell_ / std::abs(d.x) : kInf;
  const double tdy = d.y != 0.0 ? cell_ / std::abs(d.y) : kInf;

  const std::uint32_t e = next_epoch();
  double best = max_t;
  std::uint32_t found = std::numeric_limits<std::uint32_t>::max();
  std::uint64_t tests = 0, cells = 0;
  for (;;) {
    ++cells;
    const std::size_t cell = static_cast<std::size_t>(r) * static_cast<std::size_t>(cols_) + static_cast<std::size_t>(c);
    test_bucket(cell, o, d, min_t, e, best, found, tests);
    const double exit_t = std::min(tmx, tmy);
    if (found != std::numeric_limits<std::uint32_t>::max() && best <= exit_t) break;
    if (exit_t > t1) break;
    if (tmx < tmy) {
      c += sc;
      if (c < 0 || c >= cols_) break;
      tmx += tdx;
    } else {
      r += sr;
      if (r < 0 || r >= rows_) break;
      tmy += tdy;
    }
  }
  counters_.tests += tests;
  counters_.cells += cells;
  if (found == std::numeric_limits<std::uint32_t>::max()) return false;
  hal::Vec2 n = normals_[found];
  if (hal::dot(n, d) > 0.0) n = -n;
  hit->distance = best;
  hit->normal = n;
  return true;
}

}  // namespace magellan::hal::sim
