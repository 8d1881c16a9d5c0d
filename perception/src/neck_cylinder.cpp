#include "neck_cylinder.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <limits>

#include "neck_cylinder_checks.hpp"
#include "sonopath/core/angles.hpp"

namespace sonopath::perception {

namespace detail {

Eigen::Vector3d onAxis(const Eigen::Vector3d& p, const Eigen::Vector3d& axis, const Eigen::Vector3d& q) {
  return p + (q - p).dot(axis) * axis;
}

std::optional<Eigen::Vector3d> inRange(const pcl::PointXYZ& p, const core::ScanFrame& guess,
                                       const PerceptionConfig& c) {
  const Eigen::Vector3d l = guess.toLocal(p.getVector3fMap().cast<double>());
  if (!l.allFinite() || l.x() < c.cylinder_x_min_m || l.x() > c.cylinder_x_max_m) return std::nullopt;
  return l;
}

std::optional<NeckCylinder> checked(const NeckCylinder& c, const core::ScanFrame& guess,
                                    const PerceptionConfig& config, CylinderMiss* miss) {
  CylinderMiss m = CylinderMiss::kNone;
  if (!(c.radius_m >= config.cylinder_radius_min_m && c.radius_m <= config.cylinder_radius_max_m))
    m = CylinderMiss::kRadius;
  else if (core::angleBetween(c.axis, guess.rotation.col(0)) > config.cylinder_max_tilt_rad)
    m = CylinderMiss::kTilt;
  else if (!(c.rms_m <= config.cylinder_max_rms_m))
    m = CylinderMiss::kPoorFit;
  if (miss) *miss = m;
  if (m != CylinderMiss::kNone) return std::nullopt;
  return c;
}

void addModelUncertainty(NeckCylinder& c, const PerceptionConfig& config) {
  const double floor_m = config.cylinder_point_floor_m, floor_rad = config.cylinder_axis_floor_rad;
  c.point_covariance_m2 += floor_m * floor_m * Eigen::Matrix2d::Identity();
  c.axis_covariance_rad2 += floor_rad * floor_rad * Eigen::Matrix2d::Identity();
}

}  // namespace detail

using detail::addModelUncertainty;
using detail::checked;
using detail::inRange;
using detail::onAxis;

namespace {

constexpr int kStartRounds = 3;  // robust restarts of the algebraic circle
constexpr int kOuterPasses = 3;  // re-aligned to the fitted axis between passes: the tilt terms stay small
constexpr int kIterations = 20;  // Levenberg–Marquardt steps per pass
constexpr double kStepM = 1e-7;  // converged when no parameter moves more than this
constexpr double kMinScaleM = 5e-4;  // the robust scale's floor: depth noise is never below this
constexpr double kMaxStepM = 0.005, kMaxTiltStep = 0.05, kMaxEllipticityStep = 0.05;
constexpr double kMaxEllipticity = 0.2;
constexpr double kInitialDamping = 1e-6;  // Levenberg–Marquardt: relative to the normal matrix's diagonal
constexpr int kDampingAttempts = 8;
constexpr double kCauchy = 2.385;  // Cauchy weight width in robust standard deviations (95 % efficiency)

// The frame turned so that its x is `axis`, its origin moved to `point`.
core::ScanFrame aligned(const core::ScanFrame& f, const Eigen::Vector3d& point, const Eigen::Vector3d& axis) {
  core::ScanFrame a = f;
  a.origin_m = point;
  a.rotation.col(0) = axis;
  a.rotation.col(1) = (f.rotation.col(1) - f.rotation.col(1).dot(axis) * axis).normalized();
  a.rotation.col(2) = axis.cross(a.rotation.col(1));
  return a;
}

// The distance between the segments p0–p1 and q0–q1: the closest pair, each parameter clamped in turn.
double segmentDistance(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1, const Eigen::Vector3d& q0,
                       const Eigen::Vector3d& q1) {
  const Eigen::Vector3d u = p1 - p0, v = q1 - q0, w = p0 - q0;
  const double a = u.squaredNorm(), b = u.dot(v), c = v.squaredNorm(), d = u.dot(w), e = v.dot(w);
  const double det = a * c - b * b;
  double s = det > 1e-12 * a * c ? std::clamp((b * e - c * d) / det, 0.0, 1.0) : 0.0;
  double t = c > 0 ? std::clamp((b * s + e) / c, 0.0, 1.0) : 0.0;
  s = a > 0 ? std::clamp((b * t - d) / a, 0.0, 1.0) : 0.0;
  return (p0 + s * u - (q0 + t * v)).norm();
}

// A point's radial residual from the ellipse |S q| = r, over |∂|S q|/∂q|: its distance to first order
// (Sampson's), where |S q| − r alone weighs the points by 1 ± |e| around the ellipse.
struct Radial {
  Eigen::Vector2d q, sq, gradient;  // gradient: ∂|S q|/∂q
  double rho = 0, norm = 1, residual = 0;
};
Radial radial(const Eigen::Vector3d& l, const Eigen::Matrix<double, 7, 1>& p, const Eigen::Matrix2d& s) {
  Radial r;
  r.q = Eigen::Vector2d(l.y() - p(0) - p(2) * l.x(), l.z() - p(1) - p(3) * l.x());
  r.sq = s * r.q;
  r.rho = r.sq.norm();
  if (!(r.rho > 1e-9)) return r;
  r.gradient = s.transpose() * r.sq / r.rho;
  r.norm = r.gradient.norm();
  r.residual = (r.rho - p(6)) / r.norm;
  return r;
}

}  // namespace

Eigen::Matrix<double, 3, 2> NeckCylinder::perpendicular() const {
  const Eigen::Vector3d any = std::abs(axis.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  Eigen::Matrix<double, 3, 2> b;
  b.col(0) = axis.cross(any).normalized();
  b.col(1) = axis.cross(b.col(0));
  return b;
}

const char* cylinderMissName(CylinderMiss m) {
  switch (m) {
    case CylinderMiss::kNone:
      return "none";
    case CylinderMiss::kOccluded:
      return "occluded";
    case CylinderMiss::kTooFewPoints:
      return "too_few_points";
    case CylinderMiss::kNoConvergence:
      return "no_convergence";
    case CylinderMiss::kRadius:
      return "radius";
    case CylinderMiss::kTilt:
      return "tilt";
    case CylinderMiss::kPoorFit:
      return "poor_fit";
  }
  return "none";
}

CylinderFit::CylinderFit(const PerceptionConfig& config) : config_(config) {}

void CylinderFit::reserve(std::size_t points) {
  local_.reserve(points);
  residuals_.reserve(points);
}

bool CylinderFit::occluded(const core::ScanFrame& guess, const std::vector<ExclusionCapsule>& robot,
                           const std::vector<Eigen::Vector3d>& hands_m) const {
  const Eigen::Vector3d bottom = guess.toParent({config_.cylinder_x_min_m, 0, 0}),
                        top = guess.toParent({config_.cylinder_x_max_m, 0, 0});
  const double reach = config_.crop_radius_m;
  for (const auto& c : robot)
    if (segmentDistance(bottom, top, c.a_m, c.b_m) < reach + c.radius_m) return true;
  for (const auto& h : hands_m)
    if (segmentDistance(bottom, top, h, h) < reach + config_.hand_exclusion_m) return true;
  return false;
}

std::optional<NeckCylinder> CylinderFit::fit(const Cloud& neck, const core::ScanFrame& guess,
                                             CylinderMiss* miss) {
  const auto fail = [&](CylinderMiss m) -> std::optional<NeckCylinder> {
    if (miss) *miss = m;
    return std::nullopt;
  };
  local_.clear();
  for (const auto& p : neck)
    if (const auto l = inRange(p, guess, config_)) local_.push_back(*l);
  if (static_cast<int>(local_.size()) < config_.cylinder_min_points) return fail(CylinderMiss::kTooFewPoints);

  // Start: a circle fitted algebraically across the guess axis (Kåsa: v² + w² = 2 y0 v + 2 z0 w + k), twice
  // more on the points within three robust deviations of the last, so that a hand or a jaw in the crop does
  // not choose the basin the descent starts in.
  params_.setZero();
  double limit_m = std::numeric_limits<double>::infinity();
  for (int round = 0; round < kStartRounds; ++round) {
    Eigen::Matrix3d a = Eigen::Matrix3d::Zero();
    Eigen::Vector3d b = Eigen::Vector3d::Zero();
    for (const auto& l : local_) {
      if (round > 0 && std::abs(std::hypot(l.y() - params_(0), l.z() - params_(1)) - params_(6)) > limit_m)
        continue;
      const Eigen::Vector3d row(2 * l.y(), 2 * l.z(), 1.0);
      a += row * row.transpose();
      b += row * (l.y() * l.y() + l.z() * l.z());
    }
    const Eigen::Vector3d circle = a.ldlt().solve(b);
    params_(0) = circle(0), params_(1) = circle(1);
    params_(6) = std::sqrt(std::max(circle(2) + circle(0) * circle(0) + circle(1) * circle(1), 0.0));
    if (!std::isfinite(params_(6)) || params_(6) <= 0) return fail(CylinderMiss::kNoConvergence);
    residuals_.clear();
    for (const auto& l : local_)
      residuals_.push_back(std::abs(std::hypot(l.y() - params_(0), l.z() - params_(1)) - params_(6)));
    const auto mid = residuals_.begin() + static_cast<std::ptrdiff_t>(residuals_.size() / 2);
    std::nth_element(residuals_.begin(), mid, residuals_.end());
    limit_m = 3.0 * std::max(1.4826 * *mid, kMinScaleM);
  }

  core::ScanFrame frame = guess;
  for (int pass = 0; pass < kOuterPasses; ++pass) {
    if (!solve()) return fail(CylinderMiss::kNoConvergence);
    const Eigen::Vector3d point = frame.toParent({0, params_(0), params_(1)});
    const Eigen::Vector3d axis = (frame.rotation * Eigen::Vector3d(1, params_(2), params_(3))).normalized();
    if (pass + 1 == kOuterPasses) break;
    // Re-express the points about the fitted axis; the ellipse and the radius carry over.
    const core::ScanFrame next = aligned(frame, point, axis);
    const Eigen::Matrix3d turn = next.rotation.transpose() * frame.rotation;
    const Eigen::Vector3d shift = next.toLocal(frame.origin_m);
    for (auto& l : local_) l = turn * l + shift;
    params_.head<4>().setZero();
    frame = next;
  }

  NeckCylinder c;
  c.axis = (frame.rotation * Eigen::Vector3d(1, params_(2), params_(3))).normalized();
  if (c.axis.dot(guess.rotation.col(0)) < 0) c.axis = -c.axis;
  c.point_m = onAxis(frame.toParent({0, params_(0), params_(1)}), c.axis, guess.origin_m);
  // The semi-axes are r / (1 ± |e|): their mean.
  const double e = std::hypot(params_(4), params_(5));
  c.radius_m = params_(6) / std::max(1.0 - e * e, 1e-6);
  c.rms_m = rms_m_;
  c.points = static_cast<int>(local_.size());
  // The fit's covariances are in the frame's (y, z); the basis perpendicular() differs by a turn about x.
  const Eigen::Matrix<double, 3, 2> basis = c.perpendicular();
  const Eigen::Matrix2d turn = basis.transpose() * frame.rotation.rightCols<2>();
  c.point_covariance_m2 = turn * covariance_.block<2, 2>(0, 0) * turn.transpose();
  c.axis_covariance_rad2 = turn * covariance_.block<2, 2>(2, 2) * turn.transpose();
  addModelUncertainty(c, config_);
  return checked(c, guess, config_, miss);
}

double CylinderFit::cost(const Vec7& p, double width_m) const {
  Eigen::Matrix2d s;
  s << 1 + p(4), p(5), p(5), 1 - p(4);
  double sum = 0;
  for (const auto& l : local_) {
    const double u = radial(l, p, s).residual / width_m;
    sum += std::log1p(u * u);
  }
  // Cauchy's ρ = (c²/2)·log(1 + (res/c)²), and the prior ½ prior_w |e|² with prior_w = (σ/σ_e)².
  const double prior = width_m / (kCauchy * config_.cylinder_ellipticity_sigma);
  return 0.5 * width_m * width_m * sum + 0.5 * prior * prior * p.segment<2>(4).squaredNorm();
}

bool CylinderFit::solve() {
  using Vec7 = Eigen::Matrix<double, 7, 1>;
  using Mat7 = Eigen::Matrix<double, 7, 7>;
  // The ellipse's prior keeps e1, e2 determined when the skin seen is a narrow arc.
  const double prior = 1.0 / (config_.cylinder_ellipticity_sigma * config_.cylinder_ellipticity_sigma);
  Mat7 normal = Mat7::Identity();
  double damping = kInitialDamping;
  for (int it = 0; it < kIterations; ++it) {
    const double e1 = params_(4), e2 = params_(5);
    Eigen::Matrix2d s;
    s << 1 + e1, e2, e2, 1 - e1;
    // Residuals first, for the robust scale (1.4826 × their median absolute value).
    residuals_.clear();
    for (const auto& l : local_) residuals_.push_back(std::abs(radial(l, params_, s).residual));
    auto mid = residuals_.begin() + static_cast<std::ptrdiff_t>(residuals_.size() / 2);
    std::nth_element(residuals_.begin(), mid, residuals_.end());
    scale_m_ = std::max(1.4826 * *mid, kMinScaleM);
    const double width = kCauchy * scale_m_;

    normal.setZero();
    Vec7 rhs = Vec7::Zero();
    double sum_w = 0, sum_wr2 = 0;
    for (const auto& l : local_) {
      const Radial d = radial(l, params_, s);
      if (!(d.rho > 1e-9)) continue;
      const double res = d.residual;
      const double w = 1.0 / (1.0 + (res / width) * (res / width));
      const Eigen::Vector2d& g = d.gradient;
      const Eigen::Vector2d &q = d.q, &sq = d.sq;
      Vec7 j;  // of |S q| − r, over the same norm (its own change neglected: Gauss–Newton)
      j << -g.x(), -g.y(), -g.x() * l.x(), -g.y() * l.x(), (sq.x() * q.x() - sq.y() * q.y()) / d.rho,
          (sq.x() * q.y() + sq.y() * q.x()) / d.rho, -1.0;
      j /= d.norm;
      normal.selfadjointView<Eigen::Lower>().rankUpdate(j, w);
      rhs -= w * res * j;
      sum_w += w, sum_wr2 += w * res * res;
    }
    if (!(sum_w > 0)) return false;
    normal = normal.selfadjointView<Eigen::Lower>();
    rms_m_ = std::sqrt(sum_wr2 / sum_w);
    // The prior in the data's units (the objective times σ²): Σ w res² + (σ/σ_e)² (e1² + e2²).
    const double prior_w = prior * scale_m_ * scale_m_;
    normal(4, 4) += prior_w, normal(5, 5) += prior_w;
    rhs(4) -= prior_w * e1, rhs(5) -= prior_w * e2;

    // Levenberg–Marquardt: a step is taken only if it lowers the robust cost at this scale. Plain
    // Gauss–Newton on the near half of a neck can walk from the right basin into a wider, worse cylinder
    // (centre 6 cm sideways, radius 10 cm, residuals 3× larger).
    const double before = cost(params_, width);
    bool moved = false;
    Vec7 step = Vec7::Zero();
    for (int attempt = 0; attempt < kDampingAttempts; ++attempt) {
      Mat7 damped = normal;
      damped.diagonal() *= 1.0 + damping;
      const Eigen::LDLT<Mat7> ldlt(damped);
      if (ldlt.info() != Eigen::Success) return false;
      step = ldlt.solve(rhs);
      if (!step.allFinite()) return false;
      // Far from the data a linearised step can still be large: at most 5 mm of centre or radius, 3° of
      // tilt and 0.05 of ellipticity.
      const double shrink = std::max({1.0, step.head<2>().cwiseAbs().maxCoeff() / kMaxStepM,
                                      step.segment<2>(2).cwiseAbs().maxCoeff() / kMaxTiltStep,
                                      step.segment<2>(4).cwiseAbs().maxCoeff() / kMaxEllipticityStep,
                                      std::abs(step(6)) / kMaxStepM});
      step /= shrink;
      Vec7 next = params_ + step;
      // Beyond a semi-axis ratio of 1.5 it is no neck's cross-section: the arc's valley, not the data.
      if (const double e = next.segment<2>(4).norm(); e > kMaxEllipticity)
        next.segment<2>(4) *= kMaxEllipticity / e;
      if (cost(next, width) <= before) {
        params_ = next;
        damping = std::max(damping * 0.1, kInitialDamping);
        moved = true;
        break;
      }
      damping *= 10.0;
    }
    if (!moved || step.cwiseAbs().maxCoeff() < kStepM) break;
  }
  // Covariance: the weighted residual variance over the information.
  covariance_ = rms_m_ * rms_m_ * normal.inverse();
  return params_.allFinite() && params_(6) > 0;
}

}  // namespace sonopath::perception
