// Bounded-weight map adaptation (beyond paper 2.4).
#include "controller/localization/map_adapter.hpp"

#include <cmath>

#include "controller/match/cell_mapping.hpp"

namespace magellan::controller::localization {

const char* validate(const MapAdaptationOptions& o) {
  if (!(o.weight > 0.0 && o.weight <= 1.0)) return "map adaptation weight must be in (0, 1]";
  if (o.max_step < 1) return "map adaptation max_step must be >= 1";
  if (o.min_evidence < 1) return "map adaptation min_evidence must be >= 1";
  return nullptr;
}

int adapt_room_grid(grid::EvidenceGrid& room, const grid::EvidenceGrid& short_term,
                    const match::CellTransform& t, const MapAdaptationOptions& o) {
  const match::Rotation rot(t.theta);
  const int w = room.width(), h = room.height();
  const int prior = short_term.prior();
  int changed = 0;
  for (int jy = 0; jy < h; ++jy) {
    const double v = (jy + 0.5 - 0.5 * h) - t.y;
    for (int jx = 0; jx < w; ++jx) {
      const double u = (jx + 0.5 - 0.5 * w) - t.x;
      int sx = 0, sy = 0;
      if (!match::source_cell(rot, u, v, short_term.width(), short_term.height(), sx, sy))
        continue;
      const int s = short_term.log_odds(sx, sy);
      if (std::abs(s - prior) < o.min_evidence) continue;
      const int r = room.log_odds(jx, jy);
      int d = static_cast<int>(std::lround(o.weight * (s - r)));
      d = d > o.max_step ? o.max_step : d < -o.max_step ? -o.max_step : d;
      if (d == 0) continue;
      // A cell never lands exactly on the prior: "unknown" means never sensed.
      if (r + d == room.prior()) d += d > 0 ? 1 : -1;
      room.add(jx, jy, d);
      ++changed;
    }
  }
  return changed;
}

}  // namespace magellan::controller::localization
