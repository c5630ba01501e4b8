#include "host/carmen/track.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace magellan::host::carmen {

namespace {

double percentile(std::vector<double> v, double pct) {
  if (v.empty()) return 0.0;
  const auto k = static_cast<std::size_t>(std::clamp(pct / 100.0, 0.0, 1.0) * static_cast<double>(v.size() - 1));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}

// The box (log frame) the room grid must cover: the way with a margin, and the bulk of the
// laser returns.
void cover_box(const hal::carmen::CarmenLog& log, const TrackOptions& o, double box[4]) {
  std::vector<double> xs, ys;
  box[0] = box[2] = 1e300;
  box[1] = box[3] = -1e300;
  const hal::carmen::LaserGeometry& g = log.laser;
  for (const hal::carmen::LaserScan& s : log.scans) {
    box[0] = std::min(box[0], s.robot.x - o.margin_m);
    box[1] = std::max(box[1], s.robot.x + o.margin_m);
    box[2] = std::min(box[2], s.robot.y - o.margin_m);
    box[3] = std::max(box[3], s.robot.y + o.margin_m);
    const hal::Pose2 laser = s.robot * hal::Pose2{g.mount_offset_m, 0.0, 0.0};
    for (std::size_t k = 0; k < s.ranges.size(); ++k) {
      const double r = s.ranges[k];
      if (!(r > 0.0) || r >= g.max_range_m) continue;
      const hal::Vec2 p = laser.apply(hal::unit(g.start_rad + static_cast<double>(k) * g.step_rad) * r);
      xs.push_back(p.x);
      ys.push_back(p.y);
    }
  }
  box[0] = std::min(box[0], percentile(xs, o.return_percentile));
  box[1] = std::max(box[1], percentile(xs, 100.0 - o.return_percentile));
  box[2] = std::min(box[2], percentile(ys, o.return_percentile));
  box[3] = std::max(box[3], percentile(ys, 100.0 - o.return_percentile));
}

int even_cells(double extent_m, double res) {
  const int n = static_cast<int>(std::ceil(extent_m / res));
  return n + (n % 2);
}

}  // namespace

void check(const TrackOptions& o, const controller::base::OptionCheck& c) {
  c.range("revisit_radius_m", o.revisit_radius_m, 0.0, 100.0);
  c.range("revisit_gap_m", o.revisit_gap_m, 0.0, 1e4);
  c.range("margin_m", o.margin_m, 0.0, 100.0);
  c.range("return_percentile", o.return_percentile, 0.0, 50.0);
  c.range("max_room_cells", o.max_room_cells, 2, 8192);
}

std::vector<Track::Run> Track::new_runs() const {
  std::vector<Run> runs;
  for (int i = 0; i < scans(); ++i) {
    if (!new_ground[static_cast<std::size_t>(i)]) continue;
    if (!runs.empty() && runs.back().last == i - 1) runs.back().last = i;
    else runs.push_back({i, i});
  }
  return runs;
}

Track make_track(const hal::carmen::CarmenLog& log, double res, const TrackOptions& o) {
  controller::base::validate(o, "track option");
  Track t;
  double box[4];
  cover_box(log, o, box);
  RoomFrame& room = t.room;
  room.resolution_m = res;
  room.in_log = {0.5 * (box[0] + box[1]), 0.5 * (box[2] + box[3]), 0.0};
  room.width = even_cells(box[1] - box[0], res);
  room.height = even_cells(box[3] - box[2], res);
  if (room.width > o.max_room_cells || room.height > o.max_room_cells)
    throw std::runtime_error(log.source + ": the building needs a room grid of " + std::to_string(room.width) +
                             " x " + std::to_string(room.height) + " cells at " + std::to_string(res) +
                             " m, more than " + std::to_string(o.max_room_cells) + " a side");
  const hal::Pose2 to_room = room.in_log.inverse();
  double s = 0.0;
  for (std::size_t i = 0; i < log.scans.size(); ++i) {
    const hal::Pose2 p = to_room * log.scans[i].robot;
    if (i > 0) s += std::hypot(p.x - t.poses.back().x, p.y - t.poses.back().y);
    t.poses.push_back(p);
    t.distance_m.push_back(s);
  }
  for (std::size_t i = 0; i < t.poses.size(); ++i) {
    bool fresh = true;
    for (std::size_t j = 0; j < i && fresh; ++j)
      fresh = !(t.distance_m[i] - t.distance_m[j] > o.revisit_gap_m &&
                std::hypot(t.poses[i].x - t.poses[j].x, t.poses[i].y - t.poses[j].y) <= o.revisit_radius_m);
    t.new_ground.push_back(fresh);
  }
  return t;
}

}  // namespace magellan::host::carmen
