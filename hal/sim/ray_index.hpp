// Spatial index over the static segments of a world (walls, furniture, closed doors): a
// uniform grid of buckets traversed cell by cell along a ray (the DDA of Amanatides and Woo,
// "A fast voxel traversal algorithm", 1987). A ray tests only the segments of the cells it
// crosses and stops at the first cell that ends beyond its nearest hit, so the cost of a cast
// depends on the distance to the hit, not on the size of the world (docs/worlds.md).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "hal/geometry.hpp"

namespace magellan::hal::sim {

class RayIndex {
 public:
  struct Options {
    double cell_m = 0.5;                 // bucket edge; grown when the grid would be too large
    std::size_t max_cells = 1u << 22;    // bound on buckets (memory) for very large worlds
  };

  // Work counters, for profiling; not part of any result.
  struct Counters {
    std::uint64_t rays = 0;
    std::uint64_t cells = 0;     // buckets visited
    std::uint64_t tests = 0;     // ray/segment intersection tests
  };

  RayIndex(const std::vector<hal::Segment>& segments, Options options);
  explicit RayIndex(const std::vector<hal::Segment>& segments) : RayIndex(segments, Options()) {}
  RayIndex(const RayIndex&) = delete;
  RayIndex& operator=(const RayIndex&) = delete;

  // Nearest segment hit by origin + t * dir, dir of unit length, for t in (min_t, max_t].
  // Fills hit (distance and the surface normal facing the ray) and returns true, or returns
  // false when nothing is hit. Not thread-safe (the cast keeps per-segment visit marks).
  bool cast(hal::Vec2 origin, hal::Vec2 dir, double max_t, hal::RayHit* hit,
            double min_t = 1e-9) const;

  // Calls f(i) once for every segment i stored in a bucket that overlaps [lo, hi] (a
  // superset of the segments that touch the box).
  template <typename F>
  void for_each_in_box(hal::Vec2 lo, hal::Vec2 hi, F&& f) const;

  int segment_count() const { return static_cast<int>(segments_.size()); }
  const hal::Segment& segment(int i) const { return segments_[static_cast<std::size_t>(i)]; }
  double cell_m() const { return cell_; }
  int cols() const { return cols_; }
  int rows() const { return rows_; }
  const Counters& counters() const { return counters_; }

 private:
  // A segment as the inner loop wants it: start point and edge vector.
  struct Edge {
    double ax, ay, ex, ey;
  };
  std::uint32_t next_epoch() const;
  // Clips origin + t * dir, t in [t0, t1], to the grid rectangle (slab test); false when
  // nothing of it is left.
  bool clip_to_grid(hal::Vec2 origin, hal::Vec2 dir, double& t0, double& t1) const;
  // Tests the segments of bucket `cell` not yet tested in this cast (marked with `epoch`)
  // against the ray; a hit at t in (min_t, best] becomes best, its segment found.
  void test_bucket(std::size_t cell, hal::Vec2 origin, hal::Vec2 dir, double min_t,
                   std::uint32_t epoch, double& best, std::uint32_t& found,
                   std::uint64_t& tests) const;

  std::vector<hal::Segment> segments_;
  std::vector<Edge> edges_;
  std::vector<hal::Vec2> normals_;  // unit normals (either side), for the hit that is kept
  double x0_ = 0.0, y0_ = 0.0;  // grid origin (lower-left corner), m
  double cell_ = 0.5;
  double inv_cell_ = 2.0;
  int cols_ = 0, rows_ = 0;
  std::vector<std::uint32_t> cell_start_;  // bucket c holds items [cell_start_[c], [c + 1])
  std::vector<std::uint32_t> items_;       // segment indices, bucket after bucket
  mutable std::vector<std::uint32_t> mark_;  // per segment: epoch of its last test
  mutable std::uint32_t epoch_ = 0;
  mutable Counters counters_;
};

template <typename F>
void RayIndex::for_each_in_box(hal::Vec2 lo, hal::Vec2 hi, F&& f) const {
  if (cols_ == 0) return;
  int c0 = static_cast<int>((lo.x - x0_) * inv_cell_), c1 = static_cast<int>((hi.x - x0_) * inv_cell_);
  int r0 = static_cast<int>((lo.y - y0_) * inv_cell_), r1 = static_cast<int>((hi.y - y0_) * inv_cell_);
  if (hi.x < x0_ || hi.y < y0_ || c0 >= cols_ || r0 >= rows_) return;
  c0 = c0 < 0 ? 0 : c0;
  r0 = r0 < 0 ? 0 : r0;
  c1 = c1 >= cols_ ? cols_ - 1 : c1;
  r1 = r1 >= rows_ ? rows_ - 1 : r1;
  const std::uint32_t e = next_epoch();
  for (int r = r0; r <= r1; ++r)
    for (int c = c0; c <= c1; ++c) {
      const std::size_t cell = static_cast<std::size_t>(r) * static_cast<std::size_t>(cols_) + static_cast<std::size_t>(c);
      for (std::uint32_t k = cell_start_[cell]; k < cell_start_[cell + 1]; ++k) {
        const std::uint32_t s = items_[k];
        if (mark_[s] == e) continue;
        mark_[s] = e;
        f(static_cast<int>(s));
      }
    }
}

}  // namespace magellan::hal::sim
