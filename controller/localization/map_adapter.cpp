// Bounded-weight map adaptation (beyond paper 2.4).
#include "controller/localization/map_adapter.hpp"

#include <algorithm>
#include <cmath>

#include "controller/match/cell_mapping.hpp"

namespace magellan::controller::localization {

void check(const MapAdaptationOptions& o, const base::OptionCheck& c) {
  c.require(o.weight > 0.0 && o.weight <= 1.0, "weight", "must be in (0, 1]");
  c.range("max_step", o.max_step, 1, 1 << 15);
  c.range("min_evidence", o.min_evidence, 1, 1 << 15);
  c.range("edge_cells", o.edge_cells, 1, 8);
  c.range("max_correction_m", o.max_correction_m, 0.0, 1e3);
  c.range("max_correction_rad", o.max_correction_rad, 0.0, 2.0 * hal::kPi);
  c.range("persist_passes", o.persist_passes, 1, 255);
  c.range("vote_spacing_m", o.vote_spacing_m, 0.0, 1e3);
}

namespace {

// Whether any cell of g within r cells of (x, y) (Chebyshev; itself included) is occupied.
bool occupied_near(const grid::EvidenceGrid& g, int x, int y, int r) {
  for (int dy = -r; dy <= r; ++dy)
    for (int dx = -r; dx <= r; ++dx) {
      const int cx = x + dx, cy = y + dy;
      if (cx >= 0 && cy >= 0 && cx < g.width() && cy < g.height() &&
          g.state(cx, cy) == grid::CellState::kOccupied)
        return true;
    }
  return false;
}

constexpr float kNever = -1e30f;

}  // namespace

AdaptationMemory::AdaptationMemory(int cells)
    : votes_(static_cast<std::size_t>(cells), 0), last_vote_m_(static_cast<std::size_t>(cells), kNever) {}

void AdaptationMemory::clear() {
  std::fill(votes_.begin(), votes_.end(), std::uint8_t{0});
  std::fill(last_vote_m_.begin(), last_vote_m_.end(), kNever);
}

int AdaptationMemory::vote(int i, double travelled_m, double spacing_m) {
  const auto k = static_cast<std::size_t>(i);
  if (votes_[k] == 0 || travelled_m - last_vote_m_[k] >= spacing_m) {
    if (votes_[k] < 255) ++votes_[k];
    last_vote_m_[k] = static_cast<float>(travelled_m);
  }
  return votes_[k];
}

int adapt_room_grid(grid::EvidenceGrid& room, const grid::EvidenceGrid& short_term,
                    const match::CellTransform& t, const MapAdaptationOptions& o,
                    AdaptationMemory* memory, double travelled_m, int* state_changes) {
  int flips = 0;
  if (memory != nullptr && memory->cells() != room.width() * room.height()) memory = nullptr;
  const match::Rotation rot(t.theta);
  const int w = room.width(), h = room.height();
  const int prior = short_term.prior();
  int changed = 0;
  const match::CellSpan span =
      match::footprint(rot, t.x, t.y, short_term.width(), short_term.height(), w, h);
  for (int jy = span.y0; jy < span.y1; ++jy) {
    const double v = (jy + 0.5 - 0.5 * h) - t.y;
    for (int jx = span.x0; jx < span.x1; ++jx) {
      const double u = (jx + 0.5 - 0.5 * w) - t.x;
      int sx = 0, sy = 0;
      if (!match::source_cell(rot, u, v, short_term.width(), short_term.height(), sx, sy))
        continue;
      const int s = short_term.log_odds(sx, sy);
      if (std::abs(s - prior) < o.min_evidence) continue;
      // Nothing changes at an edge the two grids share: a registration a fraction of a cell
      // off would otherwise move every wall a little with each pass -- thickening, thinning,
      // drifting -- while nothing in the room moved. Occupied cells the pass confirms stay as
      // they are; free space it confirms away from any wall grows surer, so that a person
      // seen in one pass is washed out by the next.
      const grid::CellState seen = short_term.state(sx, sy);
      const grid::CellState held = room.state(jx, jy);
      if (held == grid::CellState::kUnknown && !o.extend_into_unknown) continue;
      const int cell = jy * w + jx;
      if (memory != nullptr && seen == held) memory->agree(cell);
      const int e = o.edge_cells;
      if (seen == grid::CellState::kOccupied) {
        if (held == grid::CellState::kOccupied || occupied_near(room, jx, jy, e)) continue;
      } else if (occupied_near(short_term, sx, sy, e) ||
                 (held == grid::CellState::kFree && occupied_near(room, jx, jy, 1))) {
        continue;
      }
      const int r = room.log_odds(jx, jy);
      int d = static_cast<int>(std::lround(o.weight * (s - r)));
      d = d > o.max_step ? o.max_step : d < -o.max_step ? -o.max_step : d;
      if (d == 0) continue;
      // A cell never lands exactly on the prior: "unknown" means never sensed.
      if (r + d == room.prior()) d += d > 0 ? 1 : -1;
      if (memory != nullptr && room.state_of(r + d) != held &&
          memory->vote(cell, travelled_m, o.vote_spacing_m) < o.persist_passes)
        continue;
      room.add(jx, jy, d);
      flips += room.state(jx, jy) != held;
      ++changed;
    }
  }
  if (state_changes != nullptr) *state_changes = flips;
  return changed;
}

}  // namespace magellan::controller::localization
