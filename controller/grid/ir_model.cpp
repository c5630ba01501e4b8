// Infrared proximity sensor model: short narrow beam (paper 2.2.1).
#include "controller/grid/ir_model.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "controller/grid/cell_ray.hpp"

namespace magellan::controller::grid {

void check(const IrModelOptions& o, const base::OptionCheck& c) {
  c.require(o.occupied_log_odds > 0, "occupied_log_odds", "must be positive");
  c.require(o.free_log_odds < 0, "free_log_odds", "must be negative");
}

IrModel::IrModel(const IrModelOptions& options, const hal::IrConfig& ir)
    : options_(options), ir_(ir) {
  base::validate(options_, "ir model option");
  if (ir_.count == 0) return;  // a robot without IR (a laser log): nothing to model
  if (!(ir_.max_range_m > 0.0) || !(ir_.beam_rad >= 0.0))
    throw std::invalid_argument("ir max range must be positive and beam width >= 0");
}

int IrModel::fuse(EvidenceGrid& grid, const hal::Pose2& sensor, double range_m) const {
  if (ir_.count == 0) return 0;
  if (!(range_m > 0.0) || !std::isfinite(sensor.x) || !std::isfinite(sensor.y)) return 0;
  const bool no_echo = range_m >= ir_.max_range_m;
  if (no_echo && !options_.clear_on_no_echo) return 0;
  const double range = std::min(range_m, ir_.max_range_m);
  const hal::Vec2 o{sensor.x, sensor.y};
  const hal::Vec2 end = o + hal::unit(sensor.theta) * range;

  // The cells under the beam's end arc (its centre and both edges): at most three.
  Cell hits[3];
  int hit_count = 0;
  if (!no_echo) {
    const double half = 0.5 * ir_.beam_rad;
    for (const double a : {0.0, -half, half}) {
      const auto c = grid.world_to_cell(o + hal::unit(sensor.theta + a) * range);
      if (!c) continue;
      if (std::find(hits, hits + hit_count, *c) == hits + hit_count) hits[hit_count++] = *c;
    }
  }
  int changed = 0;
  trace_cells(grid, o, end, [&](Cell c, bool last) {
    if (!no_echo && (last || std::find(hits, hits + hit_count, c) != hits + hit_count)) return;
    grid.add(c.x, c.y, options_.free_log_odds);
    ++changed;
  });
  for (int i = 0; i < hit_count; ++i) {
    grid.add(hits[i].x, hits[i].y, options_.occupied_log_odds);
    ++changed;
  }
  return changed;
}

}  // namespace magellan::controller::grid
