#include "controller/recognition/pose_uncertainty.hpp"

#include <Eigen/Dense>
#include <cmath>

#include "controller/match/reference_score.hpp"

namespace magellan::controller::recognition {

namespace {

constexpr double kStepRad = 0.017453292519943295;  // 1 deg between samples in heading

using Vec3 = Eigen::Matrix<double, 3, 1>;
using Mat3 = Eigen::Matrix<double, 3, 3>;

// Least-squares quadratic s(u) = c + g.u + 1/2 u^T A u over the 27 samples u in {-1, 0, 1}^3
// (units: cells, cells, degree steps). Returns -A, the curvature.
Mat3 fit_curvature(const std::array<double, 27>& s) {
  Eigen::Matrix<double, 27, 10> m;
  Eigen::Matrix<double, 27, 1> b;
  int r = 0;
  for (int i = -1; i <= 1; ++i)
    for (int j = -1; j <= 1; ++j)
      for (int k = -1; k <= 1; ++k, ++r) {
        const double x = i, y = j, t = k;
        m.row(r) << 1, x, y, t, 0.5 * x * x, 0.5 * y * y, 0.5 * t * t, x * y, x * t, y * t;
        b(r) = s[static_cast<std::size_t>(r)];
      }
  const Eigen::Matrix<double, 10, 1> p = (m.transpose() * m).ldlt().solve(m.transpose() * b);
  Mat3 a;
  a << p(4), p(7), p(8), p(7), p(5), p(9), p(8), p(9), p(6);
  return -a;
}

}  // namespace

PoseUncertainty pose_uncertainty(const grid::EvidenceGrid& rec, const grid::EvidenceGrid& stored,
                                 const match::CellTransform& best, int drop, double frame_rad,
                                 const PoseUncertaintyOptions& o) {
  PoseUncertainty u;
  if (!o.enabled || drop <= 0) return u;
  auto score = [&](double dx, double dy, double dt) {
    ++u.evaluations;
    return match::reference_score(rec, stored, {best.x + dx, best.y + dy, best.theta + dt * kStepRad},
                                  match::Metric::kThreeState);
  };
  std::array<double, 27> s{};
  int r = 0;
  for (int i = -1; i <= 1; ++i)
    for (int j = -1; j <= 1; ++j)
      for (int k = -1; k <= 1; ++k) s[static_cast<std::size_t>(r++)] = score(i, j, k);
  const double best_score = s[13];
  // The tie: the margin, or more when the sweep disagrees with the place on many cells.
  drop = std::max(drop, static_cast<int>(o.noise_fraction * (stored.cell_count() - best_score)));
  Mat3 h = fit_curvature(s);
  // Curvature too small (or of the wrong sign) along a direction: the score does not fall
  // there within the samples; keep the matrix invertible and let the probe measure it.
  const double h_floor = 2.0 * drop / (o.max_probe_cells * o.max_probe_cells);
  Eigen::SelfAdjointEigenSolver<Mat3> eig(h);
  Vec3 ev = eig.eigenvalues().cwiseMax(h_floor);
  Mat3 cov = eig.eigenvectors() * (2.0 * drop * ev.cwiseInverse()).asDiagonal() * eig.eigenvectors().transpose();

  // The translation block's longest axis (cells).
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> tr(cov.topLeftCorner<2, 2>());
  double major = std::sqrt(std::max(0.0, tr.eigenvalues()(1)));
  double minor = std::sqrt(std::max(0.0, tr.eigenvalues()(0)));
  const Eigen::Vector2d dir = tr.eigenvectors().col(1);
  {
    // Probe along the axis both ways at doubling distances, then halve the bracket: the first
    // distance (whole cells) at which the score is no longer a tie either way.
    auto tie = [&](int d) {
      return best_score - score(d * dir(0), d * dir(1), 0) < drop ||
             best_score - score(-d * dir(0), -d * dir(1), 0) < drop;
    };
    int lo = 0, hi = o.max_probe_cells;
    for (int d = 1; d <= o.max_probe_cells; d *= 2) {
      if (!tie(d)) {
        hi = d;
        break;
      }
      lo = d;
    }
    while (hi - lo > 1) {
      const int mid = (lo + hi) / 2;
      (tie(mid) ? lo : hi) = mid;
    }
    const double reach = hi;
    u.flat = reach >= o.probe_beyond_cells;
    // The larger of the fit and the probe: a plateau the quadratic smooths over, or a
    // curvature the whole-cell probe steps across.
    const double measured = std::max(reach, major);
    const double scale = measured / std::max(major, 1e-9);
    // Stretch the covariance along the axis to the measured reach.
    Mat3 stretch = Mat3::Identity();
    stretch.topLeftCorner<2, 2>() += (scale - 1.0) * dir * dir.transpose();
    cov = stretch * cov * stretch.transpose();
    major = measured;
  }
  // Into metres and radians, turned into the caller's frame.
  const double res = stored.resolution(), c = std::cos(frame_rad), sn = std::sin(frame_rad);
  Mat3 to_si = Mat3::Zero();
  to_si << res * c, -res * sn, 0, res * sn, res * c, 0, 0, 0, kStepRad;
  const Mat3 out = to_si * cov * to_si.transpose();
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) u.covariance[static_cast<std::size_t>(i * 3 + j)] = out(i, j);
  u.major_m = major * res;
  u.minor_m = minor * res;
  u.major_direction_rad = hal::wrap_angle(std::atan2(dir(1), dir(0)) + frame_rad);
  u.theta_rad = std::sqrt(std::max(0.0, out(2, 2)));
  u.valid = true;
  return u;
}

}  // namespace magellan::controller::recognition
