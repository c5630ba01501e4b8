// Sonar sensor model: Moravec-Elfes cone (paper 2.2.1).
#include "controller/grid/sonar_model.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace magellan::controller::grid {

void check(const SonarModelOptions& o, const base::OptionCheck& c) {
  c.require(o.occupied_log_odds > 0, "occupied_log_odds", "must be positive");
  c.require(o.free_log_odds < 0, "free_log_odds", "must be negative");
  c.require(o.arc_thickness_m > 0.0 && std::isfinite(o.arc_thickness_m), "arc_thickness_m", "must be positive");
  c.require(o.range_falloff >= 0.0 && o.range_falloff < 1.0, "range_falloff", "must be in [0, 1)");
  c.range("no_echo_free_range_m", o.no_echo_free_range_m, 0.0, 1e3);
  c.require(o.no_echo_free_scale > 0.0 && o.no_echo_free_scale <= 1.0, "no_echo_free_scale", "must be in (0, 1]");
}

SonarModel::SonarModel(const SonarModelOptions& options, const hal::SonarConfig& sonar)
    : options_(options), sonar_(sonar) {
  base::validate(options_, "sonar model option");
  if (sonar_.count == 0) return;  // a robot without sonar (a laser log): nothing to model
  if (!(sonar_.cone_rad > 0.0 && sonar_.cone_rad < hal::kPi) || !(sonar_.max_range_m > 0.0))
    throw std::invalid_argument("sonar cone must be in (0, 180) deg and max range positive");
  half_cone_ = 0.5 * sonar_.cone_rad;
  tan_half_cone_ = std::tan(half_cone_);
  for (int b = 0; b < kAngleBins; ++b) {
    const double alpha = std::atan((b + 0.5) / kAngleBins * tan_half_cone_);
    const double q = alpha / half_cone_;
    angle_weight_[b] = 1.0 - q * q;
  }
}

// One reading as the per-cell loop wants it: the beam, and the evidence weights that do not
// depend on the cell.
struct SonarModel::Reading {
  hal::Vec2 origin_m;       // the transducer
  hal::Vec2 axis;           // unit vector along the beam axis
  bool no_echo = false;     // at max range: clear the cone, mark no arc
  double range_m = 0.0;     // the reading, at least the min range
  double reach_m = 0.0;     // cells whose centre is farther are left alone
  double arc_half_m = 0.0;  // half the arc thickness
  double falloff_per_m = 0.0;    // fraction of the weight lost per metre of range
  double occupied_weight = 0.0;  // arc evidence at this range, on the axis
  double free_peak = 0.0;        // free evidence on the axis at zero range
  Cell axis_cell{-1, -1};        // takes the echo when no arc cell does; x -1: none
};

namespace {

struct CellBox {
  int x0, y0, x1, y1;  // inclusive, clipped to the grid
};

// The grid cells of the bounding box of the cone sector out to reach_m: apex, the two edge
// ends, and any axis-aligned extreme direction inside the cone.
CellBox cone_cell_box(const EvidenceGrid& grid, const hal::Pose2& sensor, double half_cone_rad,
                      double reach_m) {
  const hal::Vec2 o{sensor.x, sensor.y};
  double x0 = o.x, x1 = o.x, y0 = o.y, y1 = o.y;
  auto include = [&](double a) {
    const hal::Vec2 p = o + hal::unit(a) * reach_m;
    x0 = std::min(x0, p.x), x1 = std::max(x1, p.x), y0 = std::min(y0, p.y), y1 = std::max(y1, p.y);
  };
  include(sensor.theta - half_cone_rad);
  include(sensor.theta + half_cone_rad);
  for (int q = 0; q < 4; ++q) {
    const double cardinal = q * 0.5 * hal::kPi;
    if (std::abs(hal::wrap_angle(cardinal - sensor.theta)) <= half_cone_rad) include(cardinal);
  }
  const hal::Vec2 lo = grid.to_cell_coordinates({x0, y0});
  const hal::Vec2 hi = grid.to_cell_coordinates({x1, y1});
  return {std::max(0, static_cast<int>(std::floor(lo.x))),
          std::max(0, static_cast<int>(std::floor(lo.y))),
          std::min(grid.width() - 1, static_cast<int>(std::floor(hi.x))),
          std::min(grid.height() - 1, static_cast<int>(std::floor(hi.y)))};
}

}  // namespace

int SonarModel::fuse(EvidenceGrid& grid, const hal::Pose2& sensor, double range_m) const {
  if (sonar_.count == 0) return 0;
  if (!(range_m > 0.0) || !std::isfinite(sensor.x) || !std::isfinite(sensor.y)) return 0;
  Reading rd;
  rd.no_echo = range_m >= sonar_.max_range_m;
  rd.range_m = std::max(range_m, sonar_.min_range_m);
  rd.arc_half_m = 0.5 * options_.arc_thickness_m;
  // Cells are considered out to `reach` (cell centres): the far side of the arc, or the
  // no-echo clearing limit.
  rd.reach_m = rd.no_echo ? std::min(options_.no_echo_free_range_m, sonar_.max_range_m)
                          : rd.range_m + std::max(rd.arc_half_m, grid.resolution() * 0.7072);
  if (!(rd.reach_m > 0.0)) return 0;
  const CellBox box = cone_cell_box(grid, sensor, half_cone_, rd.reach_m);

  rd.origin_m = {sensor.x, sensor.y};
  rd.axis = hal::unit(sensor.theta);
  rd.falloff_per_m = options_.range_falloff / sonar_.max_range_m;
  rd.occupied_weight = options_.occupied_log_odds *
                       (1.0 - rd.falloff_per_m * std::min(rd.range_m, sonar_.max_range_m));
  rd.free_peak = options_.free_log_odds * (rd.no_echo ? options_.no_echo_free_scale : 1.0);
  // Close to the transducer the cone may hold no cell centre at the range; the cell on the
  // axis at the range then takes the echo, so a near obstacle is never lost.
  if (!rd.no_echo)
    rd.axis_cell = grid.world_to_cell(rd.origin_m + rd.axis * rd.range_m).value_or(Cell{-1, -1});
  return fuse_cone(grid, rd, box.x0, box.y0, box.x1, box.y1);
}

int SonarModel::fuse_cone(EvidenceGrid& grid, const Reading& rd, int cx0, int cy0, int cx1,
                          int cy1) const {
  const hal::Vec2 o = rd.origin_m, axis = rd.axis;
  const bool no_echo = rd.no_echo;
  const double range = rd.range_m, reach = rd.reach_m, arc_half = rd.arc_half_m;
  const double res = grid.resolution(), falloff = rd.falloff_per_m;
  const double occ_weight = rd.occupied_weight, free_peak = rd.free_peak;
  const Cell axis_cell = rd.axis_cell;
  bool axis_cell_marked = false;
  int changed = 0;
  for (int cy = cy0; cy <= cy1; ++cy) {
    for (int cx = cx0; cx <= cx1; ++cx) {
      const hal::Vec2 d = grid.cell_centre(cx, cy) - o;
      const double along = hal::dot(d, axis);
      if (!(along > 0.0)) continue;
      const double across = std::abs(hal::cross(axis, d));
      const double edge = along * tan_half_cone_;
      if (across > edge) continue;
      const double r = std::sqrt(along * along + across * across);
      if (r > reach) continue;
      const int bin = std::min(kAngleBins - 1, static_cast<int>(across / edge * kAngleBins));
      const double aw = angle_weight_[bin];
      double inc = 0.0;
      if (no_echo) {
        inc = free_peak * aw * (1.0 - falloff * r);
      } else {
        // Half the cell's extent along the ray: the arc crosses the cell when |r - range| is
        // within it, whatever the ray direction.
        const double radial_half = 0.5 * res * (std::abs(d.x) + std::abs(d.y)) / r;
        const double h = std::max(arc_half, radial_half);
        if (r < range - h)
          inc = free_peak * aw * (1.0 - falloff * r);
        else if (r <= range + h) {
          inc = occ_weight * aw;
          axis_cell_marked |= axis_cell == Cell{cx, cy};
        }
      }
      const int delta = static_cast<int>(std::lround(inc));
      if (delta != 0) {
        grid.add(cx, cy, delta);
        ++changed;
      }
    }
  }
  if (axis_cell.x >= 0 && !axis_cell_marked) {
    const int delta = static_cast<int>(std::lround(occ_weight));
    if (delta != 0) grid.add(axis_cell.x, axis_cell.y, delta), ++changed;
  }
  return changed;
}

}  // namespace magellan::controller::grid
