// Laser rangefinder model: narrow rays (paper 2.2.1).
#include "controller/grid/laser_model.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "controller/grid/cell_ray.hpp"

namespace magellan::controller::grid {

void check(const LaserModelOptions& o, const base::OptionCheck& c) {
  c.require(o.occupied_log_odds > 0, "occupied_log_odds", "must be positive");
  c.require(o.free_log_odds < 0, "free_log_odds", "must be negative");
  c.range("no_return_free_range_m", o.no_return_free_range_m, 0.0, 1e3);
}

LaserModel::LaserModel(const LaserModelOptions& options, const hal::LaserConfig& laser)
    : options_(options), laser_(laser) {
  base::validate(options_, "laser model option");
  if (!(laser_.max_range_m > 0.0)) throw std::invalid_argument("laser max range must be positive");
}

int LaserModel::fuse(EvidenceGrid& grid, const hal::Pose2& ray, double range_m) const {
  if (!(range_m >= laser_.min_range_m) || !(range_m > 0.0)) return 0;  // also rejects NaN
  if (!std::isfinite(ray.x) || !std::isfinite(ray.y)) return 0;
  const bool no_return = range_m >= laser_.max_range_m;
  const double length =
      no_return ? std::min(options_.no_return_free_range_m, laser_.max_range_m) : range_m;
  if (!(length > 0.0)) return 0;
  const hal::Vec2 o{ray.x, ray.y};
  int changed = 0;
  trace_cells(grid, o, o + hal::unit(ray.theta) * length, [&](Cell c, bool last) {
    grid.add(c.x, c.y, last && !no_return ? options_.occupied_log_odds : options_.free_log_odds);
    ++changed;
  });
  return changed;
}

}  // namespace magellan::controller::grid
