// Reference match score, one cell at a time (paper 2.3 and 2.4).
#include "controller/match/reference_score.hpp"

#include "controller/match/cell_mapping.hpp"

namespace magellan::controller::match {

int reference_score(const grid::EvidenceGrid& rec, const grid::EvidenceGrid& stored,
                    const CellTransform& t, Metric metric) {
  const Rotation rot(t.theta);
  const int w = stored.width();
  const int h = stored.height();
  // Under the known-only metric a stored cell outside the recognition grid's footprint scores
  // nothing; under the three-state one it scores when the stored cell is unknown.
  const CellSpan span = metric == Metric::kKnownOnly
                            ? footprint(rot, t.x, t.y, rec.width(), rec.height(), w, h)
                            : CellSpan{0, w, 0, h};
  int score = 0;
  for (int jy = span.y0; jy < span.y1; ++jy) {
    const double v = (jy + 0.5 - 0.5 * h) - t.y;
    for (int jx = span.x0; jx < span.x1; ++jx) {
      const double u = (jx + 0.5 - 0.5 * w) - t.x;
      int sx = 0, sy = 0;
      const grid::CellState r = source_cell(rot, u, v, rec.width(), rec.height(), sx, sy)
                                    ? rec.state(sx, sy)
                                    : grid::CellState::kUnknown;
      score += cell_score(r, stored.state(jx, jy), metric);
    }
  }
  return score;
}

}  // namespace magellan::controller::match
