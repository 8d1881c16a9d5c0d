#include "rigid_segment.hpp"

#include <Eigen/LU>
#include <Eigen/SVD>
#include <algorithm>
#include <array>
#include <cmath>
#include <span>
#include <stdexcept>

namespace sonopath::perception {

namespace {

using Points = RigidSegment::Points;

// The joints a fit uses, as column indices.
struct Used {
  std::array<int, kJointCount> index;
  int count = 0;
};

// The rigid motion taking the columns `use` of shape onto those of measured (least squares, no scale).
Eigen::Isometry3d fitOn(const Points& shape, const Points& measured, const Used& use) {
  Points s(3, use.count), m(3, use.count);
  for (int k = 0; k < use.count; ++k) {
    s.col(k) = shape.col(use.index[static_cast<std::size_t>(k)]);
    m.col(k) = measured.col(use.index[static_cast<std::size_t>(k)]);
  }
  return Eigen::Isometry3d(Eigen::umeyama(s, m, false));
}

// Each fitted joint's σ over a joint's (isotropic, independent joint noise): the variance of the mean, 1/m;
// the rotation's, whose information is Σ (|s|² I − s sᵀ) over the shape's offsets s from its centroid,
// times α/(2 − α) when smoothed by α a frame (an exponential average's steady variance), at the joint's
// lever arm; and the shape's own, shape_var.
void fittedNoiseFactors(const Points& shape, std::span<const int> used, const Eigen::Matrix3d& r,
                        double alpha, double shape_var, std::array<double, kJointCount>& factor) {
  const double m = static_cast<double>(used.size());
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (int i : used) centroid += shape.col(i) / m;
  Eigen::Matrix3d information = Eigen::Matrix3d::Zero();
  for (int i : used) {
    const Eigen::Vector3d s = shape.col(i) - centroid;
    information += s.squaredNorm() * Eigen::Matrix3d::Identity() - s * s.transpose();
  }
  const Eigen::Matrix3d rotation_var = r * information.inverse() * r.transpose() * (alpha / (2.0 - alpha));
  for (int i : used) {
    const Eigen::Vector3d lever = r * (shape.col(i) - centroid);
    Eigen::Matrix3d cross;
    cross << 0, -lever.z(), lever.y(), lever.z(), 0, -lever.x(), -lever.y(), lever.x(), 0;
    const double var = 1.0 / m + (cross * rotation_var * cross.transpose()).trace() / 3.0 + shape_var;
    factor[static_cast<std::size_t>(i)] = std::sqrt(var < 1.0 ? var : 1.0);  // NaN (collinear): as measured
  }
}

}  // namespace

RigidSegment::RigidSegment(std::vector<JointId> joints, double shape_time_constant_s,
                           double rotation_time_constant_s, double reset_s)
    : joints_(std::move(joints)),
      shape_time_constant_s_(shape_time_constant_s),
      rotation_time_constant_s_(rotation_time_constant_s),
      reset_s_(reset_s) {
  if (joints_.size() < 3 || joints_.size() > static_cast<std::size_t>(kJointCount))
    throw std::invalid_argument(
        "RigidSegment: a rigid fit needs three joints or more, each joint at most once");
  if (!(shape_time_constant_s > 0.0) || !(rotation_time_constant_s >= 0.0) || !(reset_s > 0.0))
    throw std::invalid_argument(
        "RigidSegment: the shape time constant and the reset gap must be > 0, the rotation's ≥ 0");
}

double RigidSegment::noiseFactor(JointId joint) const {
  for (std::size_t i = 0; i < joints_.size(); ++i)
    if (joints_[i] == joint) return started_ ? noise_factor_[i] : 1.0;
  return 1.0;
}

void RigidSegment::restart(const Body& body, std::int64_t timestamp_usec) {
  noise_factor_.fill(1.0);
  shape_.resize(3, static_cast<Eigen::Index>(joints_.size()));
  for (std::size_t i = 0; i < joints_.size(); ++i)
    shape_.col(static_cast<Eigen::Index>(i)) = body.joint(joints_[i]);
  rotation_ = Eigen::Quaterniond::Identity();
  started_ = true;
  body_id_ = body.id;
  frames_ = 1;
  last_usec_ = timestamp_usec;
}

void RigidSegment::apply(Body& body, std::int64_t timestamp_usec) {
  const int n = static_cast<int>(joints_.size());
  Points measured(3, n);
  for (int i = 0; i < n; ++i) measured.col(i) = body.joint(joints_[static_cast<std::size_t>(i)]);
  if (!measured.allFinite()) return;
  const double dt = 1e-6 * static_cast<double>(timestamp_usec - last_usec_);
  if (!started_ || body.id != body_id_ || !(dt > 0.0) || dt > reset_s_) {
    restart(body, timestamp_usec);
    return;
  }

  Used all, use;
  for (int i = 0; i < n; ++i) all.index[static_cast<std::size_t>(all.count++)] = i;
  Eigen::Isometry3d pose = fitOn(shape_, measured, all);
  for (int i = 0; i < n; ++i)
    if ((pose * shape_.col(i) - measured.col(i)).norm() <= kOutlierM)
      use.index[static_cast<std::size_t>(use.count++)] = i;
  // Fewer than three joints agree with the shape: the posture changed beyond it, so learn it again.
  if (use.count < 3) {
    restart(body, timestamp_usec);
    return;
  }
  if (use.count < n) pose = fitOn(shape_, measured, use);

  const Eigen::Quaterniond fitted_rotation(pose.linear());
  rotation_ =
      rotation_time_constant_s_ > 0.0
          ? rotation_.slerp(1.0 - std::exp(-dt / rotation_time_constant_s_), fitted_rotation).normalized()
          : fitted_rotation;
  const Eigen::Matrix3d r = rotation_.toRotationMatrix();
  // The translation follows this frame at once: the centroids under the (smoothed) rotation.
  Eigen::Vector3d shape_mean = Eigen::Vector3d::Zero(), measured_mean = Eigen::Vector3d::Zero();
  const auto used = std::span(use.index).first(static_cast<std::size_t>(use.count));
  for (int i : used) shape_mean += shape_.col(i), measured_mean += measured.col(i);
  const Eigen::Vector3d t = (measured_mean - r * shape_mean) / static_cast<double>(use.count);
  // Until the shape has averaged kShapeFrames frames its own error, the same in every frame that follows,
  // would outweigh the jitter the fit removes, and a filter downstream could not average it away: the
  // joints stay as measured (their noise independent from frame to frame) while the shape is learned.
  noise_factor_.fill(1.0);
  if (frames_ >= kShapeFrames) {
    for (int i : used) body.joint(joints_[static_cast<std::size_t>(i)]) = r * shape_.col(i) + t;
    const double alpha =
        rotation_time_constant_s_ > 0.0 ? 1.0 - std::exp(-dt / rotation_time_constant_s_) : 1.0;
    const double window = 2.0 / (1.0 - std::exp(-dt / shape_time_constant_s_)) - 1.0;
    fittedNoiseFactors(shape_, used, r, alpha, 1.0 / std::min(static_cast<double>(frames_), window),
                       noise_factor_);
  }

  // The shape learns from this frame's own fit: a running mean at first, then an exponential average.
  ++frames_;
  const double eta =
      std::max(1.0 / static_cast<double>(frames_), 1.0 - std::exp(-dt / shape_time_constant_s_));
  const Eigen::Isometry3d to_shape = pose.inverse();
  for (int i = 0; i < n; ++i) shape_.col(i) += eta * (to_shape * measured.col(i) - shape_.col(i));
  last_usec_ = timestamp_usec;
}

}  // namespace sonopath::perception
