#include "sonopath/perception/scan_line_fit.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>

#include "millimetres.hpp"

namespace sonopath::perception {

namespace {

// Outlier passes: points beyond max(σ·rms, floor) of the fit are left out of the next one.
constexpr int kRejectPasses = 3;
constexpr double kRejectSigmas = 2.5, kRejectFloor_m = 0.0015;

struct Sample {
  double x, s, r;  // scan-frame abscissa, arc length from the +y side, radius (m)
};

struct LocalFit {
  Eigen::Matrix<double, 6, 1> c = Eigen::Matrix<double, 6, 1>::Zero();  // r = c·basis(u/wx, s/ws)
  double rms_m = 0;
  int used = 0;
  bool solved = false;
};

Eigen::Matrix<double, 6, 1> basis(double u, double v) {
  return {1, u, v, u * u, u * v, v * v};
}

// Compact, smooth weight: 1 at the window's centre, 0 at its edge.
double weight(double u, double v) {
  const double a = 1 - u * u, b = 1 - v * v;
  return a > 0 && b > 0 ? a * a * b * b : 0;
}

// Weighted quadratic fit of r over `window`, coordinates scaled by the window's half-sizes to [-1, 1].
LocalFit fitWindow(const std::vector<Sample>& window, double x0, double wx, double ws) {
  Eigen::Matrix<double, 6, 6> ata = Eigen::Matrix<double, 6, 6>::Zero();
  Eigen::Matrix<double, 6, 1> atb = Eigen::Matrix<double, 6, 1>::Zero();
  LocalFit f;
  double sw = 0;
  for (const auto& p : window) {
    const double u = (p.x - x0) / wx, v = p.s / ws, w = weight(u, v);
    if (w <= 0) continue;
    const auto b = basis(u, v);
    ata.selfadjointView<Eigen::Lower>().rankUpdate(b, w);
    atb += w * p.r * b;
    sw += w;
    ++f.used;
  }
  const Eigen::LDLT<Eigen::Matrix<double, 6, 6>> ldlt(ata.selfadjointView<Eigen::Lower>());
  // A window that does not pin the quadratic down (a thin strip of points) is not a measurement.
  if (f.used < 6 || ldlt.info() != Eigen::Success || !(ldlt.rcond() > 1e-8)) return f;
  f.c = ldlt.solve(atb);
  double se = 0;
  for (const auto& p : window) {
    const double u = (p.x - x0) / wx, v = p.s / ws;
    se += weight(u, v) * std::pow(f.c.dot(basis(u, v)) - p.r, 2);
  }
  f.rms_m = std::sqrt(se / sw);
  f.solved = f.c.allFinite();
  return f;
}

// Residual of p against the fit centred at x0.
double residual(const LocalFit& f, const Sample& p, double x0, double wx, double ws) {
  return f.c.dot(basis((p.x - x0) / wx, p.s / ws)) - p.r;
}

}  // namespace

BuiltTrajectory fitScanLine(const Cloud& neck, const core::ScanFrame& frame, const PerceptionConfig& c) {
  BuiltTrajectory out;
  // The +y half of the neck in cylindrical coordinates; r̄ (the median radius near the scan line) turns
  // angles into arc lengths so that the window is a fixed size on the skin.
  std::vector<Sample> pts;
  pts.reserve(neck.size());
  for (const auto& p : neck.points) {
    const Eigen::Vector3d l = frame.toLocal(p.getVector3fMap().cast<double>());
    if (l.y() <= 0) continue;
    pts.push_back({l.x(), std::atan2(l.z(), l.y()), std::hypot(l.y(), l.z())});
  }
  std::vector<double> radii;
  for (const auto& p : pts)
    if (std::abs(p.s) < M_PI / 4) radii.push_back(p.r);  // s still holds θ here
  if (radii.size() < static_cast<std::size_t>(c.fast_min_points)) {
    out.reason = "artery side not measured: " + std::to_string(radii.size()) +
                 " points near the scan line (occluded or out of view)";
    return out;
  }
  std::nth_element(radii.begin(), radii.begin() + radii.size() / 2, radii.end());
  const double r_bar = radii[radii.size() / 2];
  for (auto& p : pts) p.s *= r_bar;
  std::sort(pts.begin(), pts.end(), [](const Sample& a, const Sample& b) { return a.x < b.x; });

  const double wx = c.fast_window_x_m, ws = c.fast_window_s_m;
  const Eigen::Vector3d axis = frame.rotation.col(0);
  std::vector<Sample> window, kept;
  for (int i = 0; i < c.traj_points; ++i) {
    const double x = c.trajectoryX(i);
    window.clear();
    double gap2 = 1e9;
    const auto lo =
        std::lower_bound(pts.begin(), pts.end(), x - wx, [](const Sample& p, double v) { return p.x < v; });
    for (auto it = lo; it != pts.end() && it->x <= x + wx; ++it)
      if (std::abs(it->s) < ws) {
        window.push_back(*it);
        gap2 = std::min(gap2, (it->x - x) * (it->x - x) + it->s * it->s);
      }
    const std::string at = "artery side not measured at x = " + mm(x) + ": ";
    if (static_cast<int>(window.size()) < c.fast_min_points) {
      out.miss(at + std::to_string(window.size()) + " points in the fit window (occluded or out of view)");
      continue;
    }
    if (std::sqrt(gap2) > c.fast_max_gap_m) {
      out.miss(at + "nearest measurement " + mm(std::sqrt(gap2)) + " away, limit " + mm(c.fast_max_gap_m) +
               " (occluded)");
      continue;
    }
    // Reweighting by hand: refit without the points far off the last fit, from the whole window each time so
    // that a point wrongly dropped early comes back. Nothing the camera sees lies inside the skin, while the
    // probe, fingers and hair stand outside it: points outside (e < 0) go beyond reject_m, inside beyond
    // twice that.
    LocalFit fit = fitWindow(window, x, wx, ws);
    for (int pass = 0; pass < kRejectPasses && fit.solved; ++pass) {
      const double reject_m = std::max(kRejectSigmas * fit.rms_m, kRejectFloor_m);
      kept.clear();
      for (const auto& p : window)
        if (const double e = residual(fit, p, x, wx, ws); e >= -reject_m && e <= 2 * reject_m)
          kept.push_back(p);
      fit = fitWindow(kept, x, wx, ws);
    }
    if (!fit.solved) {
      out.miss(at + "the points there do not determine the skin's shape");
      continue;
    }
    if (fit.rms_m > c.max_fit_rms_m) {
      out.miss(at + "poor fit, " + mm(fit.rms_m) + " RMS (limit " + mm(c.max_fit_rms_m) + ")");
      continue;
    }
    // Skin P(x, θ) = (x, r cos θ, r sin θ); at θ = 0, P_x × P_θ = (r r_x, −r, r_θ) points inward.
    const double r = fit.c[0], r_x = fit.c[1] / wx, r_theta = fit.c[2] / ws * r_bar;
    const Eigen::Vector3d skin = frame.toParent({x, r, 0});
    const Eigen::Vector3d n = (frame.rotation * Eigen::Vector3d(r * r_x, -r, r_theta)).normalized();
    out.add(skin, n, axis, c.depth_under_skin_m);
  }
  out.finish();
  return out;
}

}  // namespace sonopath::perception
