#include "scan_line_fit.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <limits>
#include <type_traits>

namespace sonopath::perception {

namespace {

// Outlier passes: points beyond max(σ·rms, floor) of the fit are left out of the next one.
constexpr int kRejectPasses = 3;
constexpr double kRejectSigmas = 2.5, kRejectFloor_m = 0.0015;
// Columns per window half-width: the window's weight along x is taken at the column's centre, a step of
// 0.2 in u (the same accuracy as 0.1 on the synthetic recordings, with half the columns to sum).
constexpr int kColumnsPerHalfWindow = 5;
// The cubic terms are fitted when, within half the window along x, the skin is measured on both sides of
// the scan line with at most this gap in v between them (15 mm of arc at the default w_s).
constexpr double kCubicMaxGapV = 0.25;
constexpr int kQuadraticSize = 6;
// The least squared diagonal entry of the normal matrix's Cholesky factor, relative to the largest, of a
// window that is a measurement.
constexpr double kMinPivotRatio = 1e-10;

// The basis u^a v^b, as exponent pairs.
constexpr std::array<int, ScanLineFit::kBasisSize> kA{0, 1, 0, 2, 1, 0, 0, 1};
constexpr std::array<int, ScanLineFit::kBasisSize> kB{0, 0, 1, 0, 1, 2, 3, 2};
constexpr std::array<std::array<double, 5>, 5> kBinomial{{
    {1, 0, 0, 0, 0},
    {1, 1, 0, 0, 0},
    {1, 2, 1, 0, 0},
    {1, 3, 3, 1, 0},
    {1, 4, 6, 4, 1},
}};

constexpr int gram(int a, int b) {
  return a * 7 + b;
}
constexpr int rhs(int a, int b) {
  return 5 * 7 + a * 4 + b;
}

// Compact, smooth weight: 1 at the window's centre, 0 at its edge.
double weight(double t) {
  const double a = 1 - t * t;
  return a > 0 ? a * a : 0;
}

// The fit c at (u, v): c · (1, u, v, u², uv, v², v³, uv²).
double evaluate(const ScanLineFit::Coefficients& c, double u, double v) {
  return c[0] + u * (c[1] + c[3] * u + c[4] * v + c[7] * v * v) + v * (c[2] + v * (c[5] + c[6] * v));
}

}  // namespace

ScanLineFit::ScanLineFit(const PerceptionConfig& config)
    : config_(config),
      column_m_(config.fast_window_x_m / kColumnsPerHalfWindow),
      x_lo_m_(config.traj_x_start_m - config.fast_window_x_m),
      x_ref_m_(0.5 * (config.traj_x_start_m + config.traj_x_end_m)) {
  const double span = config.traj_x_end_m - config.traj_x_start_m + 2 * config.fast_window_x_m;
  columns_.resize(static_cast<std::size_t>(std::ceil(span / column_m_)));
  column_nearest_.resize(columns_.size());
  fits_.resize(static_cast<std::size_t>(config.traj_points));
}

void ScanLineFit::reserve(std::size_t points) {
  samples_.reserve(points);
  radii_.reserve(points);
}

void ScanLineFit::accumulate(const Sample& p, double sign) {
  std::array<double, 5> pu;
  std::array<double, 7> pv;
  pu[0] = pv[0] = 1;
  const double xi = (p.x - x_ref_m_) / config_.fast_window_x_m;
  for (int k = 1; k < 5; ++k) pu[k] = pu[k - 1] * xi;
  for (int k = 1; k < 7; ++k) pv[k] = pv[k - 1] * p.v;
  auto& col = columns_[static_cast<std::size_t>(p.column)];
  for (int a = 0; a < 5; ++a) {
    const double wa = sign * p.w * pu[a];
    for (int b = 0; b < 7; ++b) col.m[gram(a, b)] += wa * pv[b];
    if (a < 3)
      for (int b = 0; b < 4; ++b) col.m[rhs(a, b)] += wa * p.rho * pv[b];
  }
  col.m[kMoments - 1] += sign * p.w * p.rho * p.rho;
  col.points += sign > 0 ? 1 : -1;
}

bool ScanLineFit::bin(const Cloud& neck, const core::ScanFrame& frame, BuiltTrajectory& out) {
  out.clear();
  if (neck.size() > samples_.capacity()) reserve(neck.size());
  samples_.clear();
  radii_.clear();
  const double x_hi = x_lo_m_ + column_m_ * static_cast<double>(columns_.size());
  const Eigen::Matrix3d to_local = frame.rotation.transpose();
  // The +y half in the scan frame, (x, y, z) held in (x, v, rho) until r̄ is known.
  for (const auto& q : neck.points) {
    const Eigen::Vector3d l = to_local * (q.getVector3fMap().cast<double>() - frame.origin_m);
    // Written so that a non-finite point (a PCD's invalid pixels) fails too.
    if (!(l.y() > 0 && l.x() >= x_lo_m_ && l.x() < x_hi)) continue;
    samples_.push_back({l.x(), l.z(), l.y(), 0, 0, 0, 0, true});
    if (std::abs(l.z()) < l.y()) radii_.push_back(std::sqrt(l.y() * l.y() + l.z() * l.z()));  // |θ| < 45°
  }
  if (radii_.size() < static_cast<std::size_t>(config_.fast_min_points)) {
    out.fail(core::InvalidReason::kScanLineHidden, {.value = static_cast<double>(radii_.size()),
                                                    .limit = static_cast<double>(config_.fast_min_points)});
    return false;
  }
  // r̄, the median radius near the scan line, turns angles into arc lengths so that the window is a fixed
  // size on the skin.
  const auto mid = radii_.begin() + static_cast<std::ptrdiff_t>(radii_.size() / 2);
  std::nth_element(radii_.begin(), mid, radii_.end());
  r_bar_m_ = *mid;

  for (auto& c : columns_) c = {};
  const double ws = config_.fast_window_s_m;
  const double step = (config_.traj_x_end_m - config_.traj_x_start_m) / (config_.traj_points - 1);
  // Inside the window |θ| < w_s/r̄: test that on tan θ = z/y first, the arc tangent only for those inside.
  const double theta_max = ws / r_bar_m_;
  const double tan_max = theta_max < M_PI / 2 ? std::tan(theta_max) : std::numeric_limits<double>::infinity();
  std::size_t kept = 0;
  for (const auto& s : samples_) {
    const double y = s.rho, z = s.v;
    if (std::abs(z) >= tan_max * y) continue;
    const double v = r_bar_m_ * std::atan2(z, y) / ws;
    if (std::abs(v) >= 1) continue;
    Sample p = s;
    p.v = v;
    p.rho = std::sqrt(y * y + z * z) - r_bar_m_;
    p.w = weight(v);
    p.column = std::min(static_cast<int>((s.x - x_lo_m_) / column_m_), static_cast<int>(columns_.size()) - 1);
    p.nearest = std::clamp(static_cast<int>(std::lround((s.x - config_.traj_x_start_m) / step)), 0,
                           config_.traj_points - 1);
    p.u = (s.x - config_.trajectoryX(p.nearest)) / config_.fast_window_x_m;
    samples_[kept++] = p;
    accumulate(p, 1);
    auto& col = columns_[static_cast<std::size_t>(p.column)];
    if (v < 0)
      col.v_below = std::max(col.v_below, v);
    else
      col.v_above = std::min(col.v_above, v);
  }
  samples_.resize(kept);
  return true;
}

std::pair<int, int> ScanLineFit::windowColumns(int i) const {
  const double wx = config_.fast_window_x_m, x = config_.trajectoryX(i);
  return {std::max(0, static_cast<int>(std::floor((x - wx - x_lo_m_) / column_m_))),
          std::min(static_cast<int>(columns_.size()) - 1,
                   static_cast<int>(std::floor((x + wx - x_lo_m_) / column_m_)))};
}

bool ScanLineFit::windowChanged(int i) const {
  const auto [c0, c1] = windowColumns(i);
  for (int c = c0; c <= c1; ++c)
    if (columns_[static_cast<std::size_t>(c)].changed) return true;
  return false;
}

void ScanLineFit::fitAbscissa(int i) {
  const double wx = config_.fast_window_x_m, x = config_.trajectoryX(i);
  auto& f = fits_[static_cast<std::size_t>(i)];
  f = {};
  std::array<double, kMoments> sum{};
  double v_below = -2, v_above = 2;
  const auto [c0, c1] = windowColumns(i);
  for (int c = c0; c <= c1; ++c) {
    const double wc = weight((columnCentre(c) - x) / wx);
    const auto& col = columns_[static_cast<std::size_t>(c)];
    if (wc <= 0 || col.points == 0) continue;
    for (int k = 0; k < kMoments; ++k) sum[k] += wc * col.m[k];
    f.points += col.points;
    if (std::abs(columnCentre(c) - x) < 0.5 * wx)
      v_below = std::max(v_below, col.v_below), v_above = std::min(v_above, col.v_above);
  }
  f.cubic = v_above - v_below <= kCubicMaxGapV;
  if (f.points < kBasisSize) return;
  // From ξ about x_ref to u about x: u = ξ + t.
  const double t = (x_ref_m_ - x) / wx;
  std::array<double, 5> pt{1, t, t * t, t * t * t, t * t * t * t};
  std::array<double, kMoments> m{};
  for (int a = 0; a < 5; ++a)
    for (int k = 0; k <= a; ++k) {
      const double f_ak = kBinomial[a][k] * pt[a - k];
      for (int b = 0; b < 7; ++b) m[gram(a, b)] += f_ak * sum[gram(k, b)];
      if (a < 3)
        for (int b = 0; b < 4; ++b) m[rhs(a, b)] += f_ak * sum[rhs(k, b)];
    }
  Eigen::Matrix<double, kBasisSize, kBasisSize> ata;
  Coefficients atb;
  for (int r = 0; r < kBasisSize; ++r) {
    atb[r] = m[rhs(kA[r], kB[r])];
    for (int c = 0; c < kBasisSize; ++c) ata(r, c) = m[gram(kA[r] + kA[c], kB[r] + kB[c])];
  }
  // A window that does not pin the surface down (a thin strip of points) is not a measurement: the normal
  // matrix is then (nearly) singular, which the Cholesky factor's diagonal tells (a cheap stand-in for the
  // condition number).
  const auto solve = [&](const auto& a, const auto& b, auto&& c) {
    const Eigen::LLT<std::decay_t<decltype(a.eval())>> llt(a);
    if (llt.info() != Eigen::Success) return false;
    const auto d = llt.matrixLLT().diagonal().cwiseAbs2();
    if (!(d.minCoeff() > kMinPivotRatio * d.maxCoeff())) return false;
    c = llt.solve(b);
    return true;
  };
  const bool ok = f.cubic ? solve(ata, atb, f.c)
                          : solve(ata.topLeftCorner<kQuadraticSize, kQuadraticSize>().eval(),
                                  atb.head<kQuadraticSize>().eval(), f.c.head<kQuadraticSize>());
  if (!ok) return;
  const double sw = m[gram(0, 0)];
  f.rms_m = std::sqrt(std::max(0.0, (sum[kMoments - 1] - f.c.dot(atb)) / sw));
  f.solved = f.c.allFinite() && sw > 0;
}

bool ScanLineFit::reweight() {
  bool changed = false;
  for (auto& c : columns_) c.changed = false;
  for (auto& p : samples_) {
    const auto& f = fits_[static_cast<std::size_t>(p.nearest)];
    if (!f.solved) continue;
    const double e = evaluate(f.c, p.u, p.v) - p.rho;
    const double reject_m = std::max(kRejectSigmas * f.rms_m, kRejectFloor_m);
    const bool in = e >= -reject_m && e <= 2 * reject_m;
    if (in == p.inlier) continue;
    accumulate(p, in ? 1 : -1);
    p.inlier = in;
    columns_[static_cast<std::size_t>(p.column)].changed = changed = true;
  }
  return changed;
}

double ScanLineFit::nearestGap(int i) const {
  const double wx = config_.fast_window_x_m, x = config_.trajectoryX(i);
  double gap2 = std::numeric_limits<double>::infinity();
  for (std::size_t c = 0; c < columns_.size(); ++c) {
    if (std::abs(columnCentre(static_cast<int>(c)) - x) > wx + column_m_) continue;
    const auto& p = column_nearest_[c];
    gap2 = std::min(gap2, (p.x() - x) * (p.x() - x) + p.y() * p.y());
  }
  return std::sqrt(gap2);
}

void ScanLineFit::solve(const core::ScanFrame& frame, BuiltTrajectory& out) {
  const int n = config_.traj_points;
  for (int i = 0; i < n; ++i) fitAbscissa(i);
  for (int pass = 0; pass < kRejectPasses && reweight(); ++pass)
    for (int i = 0; i < n; ++i)
      if (windowChanged(i)) fitAbscissa(i);

  // The measured point nearest the scan line in each column stands for the column in the gap test: the gap
  // found is at most one column width longer than the true one, never shorter.
  const double inf = std::numeric_limits<double>::infinity();
  std::fill(column_nearest_.begin(), column_nearest_.end(), Eigen::Vector2d(inf, inf));
  for (const auto& p : samples_) {
    auto& near = column_nearest_[static_cast<std::size_t>(p.column)];
    const double s = p.v * config_.fast_window_s_m;
    if (p.inlier && std::abs(s) < std::abs(near.y())) near = {p.x, s};
  }

  const double wx = config_.fast_window_x_m, ws = config_.fast_window_s_m;
  const Eigen::Vector3d axis = frame.rotation.col(0);
  for (int i = 0; i < n; ++i) {
    const double x = config_.trajectoryX(i);
    const auto& f = fits_[static_cast<std::size_t>(i)];
    if (f.points < config_.fast_min_points) {
      out.miss(core::InvalidReason::kTooFewPoints, {.x_m = x,
                                                    .value = static_cast<double>(f.points),
                                                    .limit = static_cast<double>(config_.fast_min_points)});
      continue;
    }
    if (const double gap = nearestGap(i); gap > config_.fast_max_gap_m) {
      out.miss(core::InvalidReason::kMeasurementTooFar,
               {.x_m = x, .value = gap, .limit = config_.fast_max_gap_m});
      continue;
    }
    if (!f.solved) {
      out.miss(core::InvalidReason::kShapeUndetermined, {.x_m = x});
      continue;
    }
    if (f.rms_m > config_.max_fit_rms_m) {
      out.miss(core::InvalidReason::kPoorFit, {.x_m = x, .value = f.rms_m, .limit = config_.max_fit_rms_m});
      continue;
    }
    // Skin P(x, θ) = (x, r cos θ, r sin θ); at θ = 0, P_x × P_θ = (r r_x, −r, r_θ) points inward.
    const double r = r_bar_m_ + f.c[0], r_x = f.c[1] / wx, r_theta = f.c[2] / ws * r_bar_m_;
    const Eigen::Vector3d skin = frame.toParent({x, r, 0});
    const Eigen::Vector3d normal = (frame.rotation * Eigen::Vector3d(r * r_x, -r, r_theta)).normalized();
    out.add(skin, normal, axis, config_.depth_under_skin_m);
  }
  out.finish();
}

void ScanLineFit::fit(const Cloud& neck, const core::ScanFrame& frame, BuiltTrajectory& out) {
  if (bin(neck, frame, out)) solve(frame, out);
}

BuiltTrajectory fitScanLine(const Cloud& neck, const core::ScanFrame& frame, const PerceptionConfig& config) {
  BuiltTrajectory out;
  ScanLineFit(config).fit(neck, frame, out);
  return out;
}

}  // namespace sonopath::perception
